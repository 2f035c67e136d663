# Message types: C sources and headers generated into build/lcmtypes (never
# committed), compiled into one library; Java classes into a jar for lcm-spy.
LCM_DEFS := $(sort $(wildcard lcmtypes/*.lcm))
LCM_C_SRCS := $(patsubst lcmtypes/%.lcm,$(GEN)/cdsr_%.c,$(LCM_DEFS))
LCM_C_HEADERS_STAMP := $(GEN)/.stamp
LCM_JAR := build/cdsr_lcmtypes.jar

$(LCM_C_HEADERS_STAMP): $(LCM_DEFS)
	@mkdir -p $(GEN)
	lcm-gen -c --c-cpath $(GEN) --c-hpath $(GEN) $(LCM_DEFS)
	@touch $@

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
