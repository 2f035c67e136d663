# Message types: C sources and headers generated into build/lcmtypes (never
# committed), compiled into one library; Java classes into a jar for lcm-spy.
# With them, from the same files, the wire schema lib/wire.c checks every
# received message against (tools/lcm-wire-schema): generated, so that it
# cannot drift from the types.
LCM_DEFS := $(sort $(wildcard lcmtypes/*.lcm))
WIRE_SCHEMA_SRC := $(GEN)/cdsr_wire_schema.c
LCM_C_SRCS := $(patsubst lcmtypes/%.lcm,$(GEN)/cdsr_%.c,$(LCM_DEFS)) $(WIRE_SCHEMA_SRC)
LCM_C_HEADERS_STAMP := $(GEN)/.stamp
LCM_JAR := build/cdsr_lcmtypes.jar

$(LCM_C_HEADERS_STAMP): $(LCM_DEFS) tools/lcm-wire-schema
	@mkdir -p $(GEN)
	lcm-gen -c --c-cpath $(GEN) --c-hpath $(GEN) $(LCM_DEFS)
	python3 tools/lcm-wire-schema -o $(GEN) $(LCM_DEFS)
	@touch $@

# The schema is ours: compiled with our warnings.
$(OBJ)/$(WIRE_SCHEMA_SRC:.c=.o): $(WIRE_SCHEMA_SRC) $(LCM_C_HEADERS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@

$(LCM_C_SRCS): $(LCM_C_HEADERS_STAMP)

# Generated code is not ours: compile it without our warning set.
$(OBJ)/$(GEN)/%.o: $(GEN)/%.c $(LCM_C_HEADERS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -std=gnu11 -g $(OPT) $(SAN_FLAGS) $(SAN_GEN_FLAGS) $(PKG_CFLAGS) -c $< -o $@

$(eval $(call library,cdsr_lcmtypes,$(LCM_C_SRCS)))

$(LCM_JAR): $(LCM_DEFS)
	@rm -rf build/java && mkdir -p build/java/src build/java/classes
	lcm-gen -j --jpath build/java/src $(LCM_DEFS)
	javac -nowarn -cp /usr/share/java/lcm.jar -d build/java/classes $$(find build/java/src -name '*.java')
	jar cf $@ -C build/java/classes .
