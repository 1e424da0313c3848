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
	$(BUILD)/baryon render --size 640x480 --overlay axes=robot,base,lower_arm,upper_arm,hand --axis-length 0.8 --overlay-on-top --caption "Each joint's frame at its world transform: x red, y green, z blue" -o docs/overlay-frames.png
	$(BUILD)/baryon render --size 640x480 --overlay ray=-0.8,1.05,3.5,1.47,-1.5,-1.01 --normal-length 0.6 --label -0.8,1.05,3.5=origin --caption "A picked ray: its hit, geometric normal (magenta), shading normal (cyan)" -o docs/overlay-ray.png
	$(BUILD)/baryon render builtin:sphere:300 --size 320x240 --shading flat --overlay normals --overlay face-normals --normal-length 0.25 --caption "Rendering normals (cyan) at the vertices, geometric normals (magenta) at the faces" -o docs/overlay-normals.png

deps:
	@tools/install-deps

clean:
	rm -rf $(BUILD) out
