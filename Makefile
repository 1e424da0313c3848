# The two commands a fresh clone needs:
#   make demo   install what is missing, build (Release), render the default scene to out/demo.png
#   make test   install what is missing, build, run every test through CTest
BUILD ?= build
JOBS ?= 2

.PHONY: demo test build deps clean gallery lecture-gallery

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
	$(BUILD)/baryon render examples/scenes/ellipsoid.json --compare normal-transform=direction,inverse-transpose,none -o docs/normal-transform.png
	$(BUILD)/baryon render --size 160x120 --compare samples=1,4 --zoom 4 -o docs/samples-1-4.png
	$(BUILD)/baryon render examples/scenes/lecture/shared_edge.obj --size 16x16 --orthographic --eye 8,8,5 --target 8,8,0 --shading unlit --zoom 4,4,8,8 -o docs/zoom-shared-edge.png
	$(BUILD)/baryon render examples/scenes/lecture/shared_edge.obj --size 16x16 --orthographic --eye 8,8,5 --target 8,8,0 --shading unlit --samples 4 --zoom 4,4,8,8 -o docs/zoom-shared-edge-4x.png
	$(BUILD)/baryon render /usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf --size 320x240 --eye 1.5,1.2,2.2 --target 0,0,0 --samples 4 -o docs/textured-box.png
	$(BUILD)/baryon render examples/scenes/checker_floor.json --size 320x214 --compare texture-interpolation=affine,perspective -o docs/texture-interpolation.png
	$(BUILD)/baryon render examples/scenes/robot_arm.json --size 320x240 --frames 0:47 --fps 12 --quiet -o docs/arm.gif
	$(BUILD)/baryon render examples/scenes/robot_arm.json --size 240x180 --time-range 0:4 --filmstrip 5 --quiet -o docs/arm-filmstrip.png
	$(BUILD)/baryon render examples/scenes/checker_floor.json --size 420x280 --shading mip-level --caption "Mip level sampled: 0 blue, 1 cyan, 2 green, 3 yellow, 4 red, 5+ magenta" -o docs/mip-level.png
	@$(MAKE) --no-print-directory lecture-gallery

# The lecture handout's pictures and printed numbers (docs/lecture.md), one block per section.
LECTURE := docs/lecture
SCENES := examples/scenes/lecture
BARYON := $(BUILD)/baryon
RAY := 0,5,10,0,-0.3,-1
ARM_VIEW := --size 640x480 --eye 4.5,4,10 --target -0.6,1.6,-0.2
# Printed output into FILE: written to FILE.tmp, renamed when the command succeeded.
save = > $(1).tmp && mv $(1).tmp $(1)
EDGE := $(SCENES)/shared_edge.obj --size 16x16 --orthographic --eye 8,8,5 --target 8,8,0 --zoom 24

lecture-gallery: build
	@mkdir -p $(LECTURE)
# 1. Scene graphs and instancing
	$(BUILD)/example_instancing $(LECTURE)/instancing.png --size 960x540 --eye 13,17,29 --target 0,0,0 \
	    $(call save,$(LECTURE)/instancing.txt)
	$(BARYON) info examples/scenes/instancing.json $(call save,$(LECTURE)/instancing_info.txt)
	$(BARYON) render examples/scenes/instancing.json --size 960x540 --overlay bounds --overlay labels \
	    --caption "one ring mesh stored once, drawn by 11 nodes" -o $(LECTURE)/instancing_bounds.png
# 2. The articulated robot arm
	$(BARYON) render --arm 0,0,0 $(ARM_VIEW) --caption "yaw 0, shoulder 0, elbow 0: upright" \
	    -o $(LECTURE)/arm_upright.png
	$(BARYON) render --arm 0,60,0 $(ARM_VIEW) --caption "shoulder 60: the elbow and the hand go with it" \
	    -o $(LECTURE)/arm_shoulder.png
	$(BARYON) render --arm 0,60,60 $(ARM_VIEW) --caption "shoulder 60, elbow 60: the elbow turns in the lower arm's frame" \
	    -o $(LECTURE)/arm_elbow.png
	$(BARYON) render --arm 90,60,60 $(ARM_VIEW) --caption "yaw 90: the base turns everything above it" \
	    -o $(LECTURE)/arm_yaw.png
	$(BARYON) render examples/scenes/robot_arm.json --size 800x600 \
	    --set lower_arm.rotate=0,0,1,-50 --set upper_arm.rotate=0,0,1,-70 \
	    --overlay axes=robot,base,lower_arm,upper_arm,hand --overlay labels=base,lower_arm,upper_arm,hand --overlay-on-top \
	    --caption "each joint's frame: M = M_robot M_base M_lower M_upper M_hand" \
	    -o $(LECTURE)/arm_frames.png
# 3. Transforming positions, directions and normals
	$(BARYON) info $(SCENES)/ellipsoid.json --world $(call save,$(LECTURE)/ellipsoid_world.txt)
	$(BARYON) render $(SCENES)/ellipsoid.json --overlay axes --overlay-on-top \
	    --caption "M = T(1,1,0) S(1,2,1): the frame's y axis is twice as long" \
	    -o $(LECTURE)/ellipsoid_frame.png
# 4. The wrong normal and the right one
	$(BARYON) render $(SCENES)/ellipsoid.json --size 480x480 --overlay normals=8 --normal-length 0.35 \
	    --compare normal-transform=direction,inverse-transpose \
	    --compare-captions "wrong: n' = M_L n","right: n' = M_L^-T n" \
	    -o $(LECTURE)/normal_wrong_right.png
	$(BARYON) render $(SCENES)/ellipsoid.json --size 480x480 --normal-transform none \
	    --overlay normals=8 --normal-length 0.35 --caption "none: the unit sphere's normals, untransformed" \
	    -o $(LECTURE)/normal_none.png
# 5. Ray casting through the hierarchy: t versus distance
	$(BARYON) pick --ray $(RAY) $(call save,$(LECTURE)/pick_ray.txt)
	$(BARYON) pick --ray 0,5,10,0,-0.6,-2 $(call save,$(LECTURE)/pick_ray_long.txt)
	$(BARYON) pick --ray $(RAY) --trace $(call save,$(LECTURE)/pick_trace.txt)
	$(BARYON) render --size 800x600 --overlay ray=$(RAY) --overlay axes=lower_arm --overlay-on-top \
	    --caption "the ray, its hit, the geometric and the shading normal" \
	    -o $(LECTURE)/ray.png
	$(BARYON) render --shading depth --size 640x480 --caption "depth: the visible range (the ground sets the far end)" \
	    -o $(LECTURE)/depth.png
	$(BARYON) render --shading depth --size 640x480 --depth-range 6,13 --caption "depth range 6..13: the arm and the rings use the whole ramp" \
	    -o $(LECTURE)/depth_range.png
# 6. Barycentric coordinates and the inside test
	$(BARYON) render $(SCENES)/triangle.json --label -1.2,-0.9,0=p1 --label 1.3,-0.7,0=p2 --label -0.1,1,0=p3 \
	    --label 0,0,0=inside --label 1.2,0.6,0=outside --overlay-on-top \
	    --caption "(alpha, beta, gamma) as (R, G, B)" -o $(LECTURE)/triangle_barycentric.png
	$(BARYON) pick $(SCENES)/triangle.json --ray 0,0,5,0,0,-1 --triangle triangle:0 $(call save,$(LECTURE)/inside.txt)
	$(BARYON) pick $(SCENES)/triangle.json --ray 1.2,0.6,5,0,0,-1 --triangle triangle:0 $(call save,$(LECTURE)/outside.txt)
	$(BARYON) render $(SCENES)/coarse_sphere.json --shading barycentric --wireframe --wireframe-color 1,1,1 \
	    --caption "every triangle: red at p1, green at p2, blue at p3" -o $(LECTURE)/sphere_barycentric.png
# 7. Flat versus interpolated shading
	$(BARYON) render $(SCENES)/coarse_sphere.json --size 400x400 --compare-shading flat,gouraud,phong \
	    -o $(LECTURE)/shading.png
	$(BUILD)/example_shading $(LECTURE)/shading_grid.png --size 320x320
# 8. The two normals
	$(BARYON) render $(SCENES)/coarse_sphere.json --shading flat --overlay face-normals --normal-length 0.4 \
	    --caption "geometric normals: one per face, for flat shading and hits" \
	    -o $(LECTURE)/normals_geometric.png
	$(BARYON) render $(SCENES)/coarse_sphere.json --shading phong --overlay normals --normal-length 0.4 \
	    --caption "rendering normals: one per vertex, interpolated" \
	    -o $(LECTURE)/normals_rendering.png
	$(BARYON) pick $(SCENES)/coarse_sphere.json --pixel 300,170 $(call save,$(LECTURE)/two_normals.txt)
# 9. Boundary rules
	$(BARYON) render $(EDGE) --shading unlit --caption "rasterizer: top-left rule" \
	    -o $(LECTURE)/edge_raster.png
	$(BARYON) render $(EDGE) --shading unlit --renderer raycast --caption "ray caster: watertight tie-break" \
	    -o $(LECTURE)/edge_raycast.png
	$(BARYON) render $(EDGE) --crosscheck --crosscheck-threshold 0 -o $(LECTURE)/edge_crosscheck.png \
	    $(call save,$(LECTURE)/edge_crosscheck.txt)

deps:
	@tools/install-deps

clean:
	rm -rf $(BUILD) out
