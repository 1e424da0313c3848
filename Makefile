# The two commands a fresh clone needs:
#   make demo   install what is missing, build (Release), render the default scene to out/demo.png
#   make test   install what is missing, build, run every test through CTest
BUILD ?= build
JOBS ?= 2

.PHONY: demo test build deps clean gallery

demo: build
	@mkdir -p out
	$(BUILD)/baryon render -o out/demo.png
	@echo "wrote out/demo.png"

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j$(JOBS)

# The README's pictures, made by the project's own commands.
gallery: build
	$(BUILD)/baryon render --size 640x480 -o docs/demo.png
	$(BUILD)/example_shading docs/shading.png
	$(BUILD)/baryon render --size 640x480 --shading barycentric -o docs/barycentric.png
	$(BUILD)/baryon render --size 640x480 --wireframe -o docs/wireframe.png
	$(BUILD)/baryon render --size 320x240 --compare-shading flat,gouraud,phong,normal -o docs/compare-shading.png
	$(BUILD)/baryon render examples/scenes/ellipsoid.json --compare normal-transform=direction,inverse-transpose,none -o docs/normal-transform.png

deps:
	@tools/install-deps

clean:
	rm -rf $(BUILD) out
