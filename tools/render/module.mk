# cdsr-render: world files to PNGs (OpenCV only in canvas.cpp).
# `make figures` renders every data/worlds/*.world into build/figures/:
# NAME.png (taught regions) and NAME-TYPE.png per region type (taught region
# and annotations of TYPE).
RENDER_LIB_SRCS := tools/render/render.c tools/render/overlay.c tools/render/canvas.cpp
$(eval $(call library,cdsr_render,$(RENDER_LIB_SRCS)))
RENDER_LDFLAGS := -lopencv_imgcodecs -lopencv_imgproc -lopencv_core
$(eval $(call program,cdsr-render,tools/render/main.c,$(LIB_cdsr_render) $(LIB_cdsr_core),$(RENDER_LDFLAGS)))

$(OBJ)/tools/render/canvas.o: CXXFLAGS += -I/usr/include/opencv4

FIGURE_WORLDS := $(wildcard data/worlds/*.world)
figures: $(BIN)/cdsr-render
	@mkdir -p build/figures
	@set -e; for w in $(FIGURE_WORLDS); do \
	  n=$$(basename $$w .world); \
	  $(BIN)/cdsr-render $$w --split -o build/figures/$$n.png; \
	  echo "build/figures/$$n.png"; \
	done
