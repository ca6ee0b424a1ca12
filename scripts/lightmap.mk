# The adaptive lightmap pipeline as a make build (scripts/lightmap is the
# friendly wrapper):
#
#   make -f scripts/lightmap.mk SCENE=scenes/demo.gltf OUT=out/demo \
#        [RESOLUTION=512] [TEXELS_PER_UNIT=T] [SAMPLES=64] [PASSES=1] [EFFECTS=direct,ao,indirect] \
#        [UNWRAP_OPTS=...] [BAKE_OPTS=...] [WAVELET_OPTS=...] [RELAX_OPTS=...] \
#        [LAYOUT=warp|mesh] [CELL=S] [REMAP_OPTS=...] [COMPOSE_OPTS=...]
#
# unwrap → bake (pass 0) → wavelet → relax → bake (pass 1) → ... → compose.
# LAYOUT=warp (the default): the meshes keep the standard TEXCOORD_1 and each
# pass bakes through the relaxed warp map (relax --atlas, bake --warp), which
# ships beside the lightmap; a later pass composes its warp after the last.
# LAYOUT=mesh: remap moves the vertices' TEXCOORD_1 through the warp instead
# (refining the meshes within its byte budget); no warp map ships.
# Every intermediate stays in OUT under a stable name. Options are
# dependencies too: changing RELAX_OPTS re-runs relax and what follows it,
# nothing before. Every tool writes its output atomically, so a failed stage
# leaves nothing behind and the next run resumes where it stopped.

SCENE ?= $(error SCENE is not set: make -f scripts/lightmap.mk SCENE=scene.gltf OUT=dir)
OUT ?= out/$(basename $(notdir $(SCENE)))
ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))..)
BIN ?= $(ROOT)/build/bin
RESOLUTION ?= 512
SAMPLES ?= 64
PASSES ?= 1
LAYOUT ?= warp
# Texels per warp cell side (relax --cell): the warp map is (RESOLUTION/CELL + 1)² nodes.
# S = 2 loses least where the warp helps least with RGBA16F and never loses
# with BC6H (docs/benchmarks/error_vs_bytes.md "Which S", where S = 4 and 8
# lose less with BC6H alone), at a quarter of S = 1's relax; where 2 does
# not divide the resolution, 1.
DEFAULT_CELL := 2
ifeq ($(origin CELL),undefined)
CELL := $(shell for s in $(DEFAULT_CELL) 1; do [ $$(($(RESOLUTION) % $$s)) -eq 0 ] && echo $$s && break; done)
endif
ifeq ($(filter warp mesh,$(LAYOUT)),)
$(error LAYOUT must be warp or mesh, not "$(LAYOUT)")
endif
EFFECTS ?= direct
THREADS ?= 0
# Texels per metre; empty: the largest density that fits one atlas. Given,
# unwrap packs as many RESOLUTION² pages as the charts need.
TEXELS_PER_UNIT ?=
UNWRAP_OPTS ?=
BAKE_OPTS ?=
# gamma < 1 lifts the weak transition energy of penumbrae and shadow tails.
# The gradient's band around an edge is as wide as the filter in texels, so a
# fixed filter narrows it in metres as the resolution grows: from 768² on the
# 16-tap d16 replaces d4 (docs/wavelet.md "The filter against the resolution").
wide_filter := $(shell [ $(RESOLUTION) -ge 768 ] && echo --filter d16)
WAVELET_OPTS ?= $(strip --gamma 0.5 $(wide_filter))
# --dynamic: the transfer coefficient at each edge's stability bound. The
# warp follows the springs, not k; the coefficient only sets how many steps
# the energy takes to even out where the schedule's correction leaves steps
# to do (docs/relax.md §6).
RELAX_OPTS ?= --dynamic
# LAYOUT=mesh: remap refines the meshes where the warp bends them (within its
# byte budget, --max-added-bytes) and damps the warp only where splitting
# cannot help (docs/remap.md).
REMAP_OPTS ?=
COMPOSE_OPTS ?=

COMMON := --quiet --threads $(THREADS)
STAGE := $(ROOT)/scripts/stage $(OUT)
comma := ,
effects := $(subst $(comma), ,$(EFFECTS))

# $(call options,NAME,TEXT): a file under OUT/.options whose content is TEXT,
# rewritten (and so newer) only when TEXT changes.
options = $(shell mkdir -p $(OUT)/.options && f=$(OUT)/.options/$(1) && \
  { [ -f $$f ] && [ "$$(cat $$f)" = '$(2)' ] || printf '%s' '$(2)' > $$f; } && echo $$f)

unwrap_flags := --resolution $(RESOLUTION) $(if $(TEXELS_PER_UNIT),--texels-per-unit $(TEXELS_PER_UNIT)) $(UNWRAP_OPTS)
unwrap_options := $(call options,unwrap,$(unwrap_flags))
bake_options := $(call options,bake,--samples $(SAMPLES) $(BAKE_OPTS))
wavelet_options := $(call options,wavelet,$(WAVELET_OPTS))
relax_options := $(call options,relax,$(LAYOUT) $(CELL) $(RELAX_OPTS))
remap_options := $(call options,remap,$(REMAP_OPTS))
compose_options := $(call options,compose,$(EFFECTS) $(COMPOSE_OPTS))
# The pictures' viewpoint (preview --camera ex,ey,ez,tx,ty,tz[,fov]; empty:
# the scene's glTF camera, else a view framing the scene).
CAMERA ?=
pictures_options := $(call options,pictures,$(CAMERA))

# Pages: with TEXELS_PER_UNIT the atlas may have several
# (docs/unwrap.md "Pages"). Page 0's files are in OUT, page p's in
# OUT/page<p> under the same names; every stage but unwrap and compose runs
# once per page, the pages in parallel under -j. pages.mk, written from
# unwrap's report, sets PAGES: make builds it (so the atlas) first and reads
# this file again.
PAGES := 1
include $(OUT)/pages.mk
pages := $(shell seq 0 $$(($(PAGES) - 1)))
page_dir = $(if $(filter 0,$(1)),$(OUT),$(OUT)/page$(1))
page_tag = $(if $(filter 0,$(1)),,-page$(1))
# $(call each_page,OPTION,NAME): OPTION page_dir/NAME for every page, in page order.
each_page = $(foreach p,$(pages),$(1) $(call page_dir,$(p))/$(2))
in_pages = $(foreach p,$(pages),$(call page_dir,$(p))/$(1))

# Stable names of pass k: pass 1 is gradient.exr, warp.exr, pass1.exr (and
# adaptive.gltf for the mesh layout); later passes number their files
# (gradient2.exr, ...). Not named `suffix`: $(call) of a built-in's name runs
# the built-in.
pass_suffix = $(if $(filter 1,$(1)),,$(1))
previous = $(shell echo $$(($(1)-1)))
warp_name = warp$(call pass_suffix,$(1)).exr
# $(call warp_of,PASS,PAGE)
warp_of = $(call page_dir,$(2))/$(call warp_name,$(1))
passes := $(shell seq 1 $(PASSES))
last_page := $(lastword $(pages))
ifeq ($(LAYOUT),warp)
# The mesh of every pass is the atlas; pass k's lightmap of page p is baked through warp k of page p.
layout = $(OUT)/atlas.gltf
warp_flag = $(if $(filter 0,$(1)),,--warp $(call warp_of,$(1),$(2)))
final_warps := $(call in_pages,$(call warp_name,$(PASSES)))
final_warp_flags := $(call each_page,--warp,$(call warp_name,$(PASSES)))
else
# Pass k's mesh: remap moves page 0's TEXCOORD_1 through its warp, then
# page 1's, ...; the last page's output is adaptive<k>.gltf.
layout = $(if $(filter 0,$(1)),$(OUT)/atlas.gltf,$(OUT)/adaptive$(call pass_suffix,$(1)).gltf)
# $(call remapped,PASS,PAGE): the mesh after remapping pages 0..PAGE of pass PASS.
remapped = $(if $(filter $(last_page),$(2)),$(call layout,$(1)),$(OUT)/adaptive$(call pass_suffix,$(1))-page$(2).gltf)
remap_input = $(if $(filter 0,$(2)),$(call layout,$(call previous,$(1))),$(call remapped,$(1),$(call previous,$(2))))
warp_flag =
final_warps :=
final_warp_flags :=
endif
final_layout := $(call layout,$(PASSES))

.PHONY: all
all: $(OUT)/final.exr $(OUT)/final.gltf $(OUT)/standard.gltf $(OUT)/report.json $(OUT)/pictures.stamp

$(OUT)/atlas.gltf: $(SCENE) $(unwrap_options) $(BIN)/unwrap
	@mkdir -p $(OUT)
	$(STAGE) unwrap $(BIN)/unwrap $(SCENE) -o $@ $(COMMON) --report $(OUT)/atlas-report.json $(unwrap_flags)

$(OUT)/pages.mk: $(OUT)/atlas.gltf
	python3 -c 'import json, sys; print("PAGES :=", json.load(open(sys.argv[1]))["atlas"]["pages"])' \
	  $(OUT)/atlas-report.json > $@.tmp && mv $@.tmp $@

# The standard layout's bake of one page (pass 0).
define standard_bake
$(call page_dir,$(1))/pass0.exr: $(OUT)/atlas.gltf $(bake_options) $(BIN)/bake
	@mkdir -p $$(@D)
	$$(STAGE) bake-pass0$(call page_tag,$(1)) $(BIN)/bake $$< -o $$@ $(COMMON) --page $(1) --effect direct --samples $(SAMPLES) $(BAKE_OPTS)
endef
$(foreach p,$(pages),$(eval $(call standard_bake,$(p))))

# One modification pass on one page: the lightmap of pass k-1 gives warp k,
# and (mesh layout) layout k.  $(call modification_pass,PASS,PAGE)
define modification_pass
$(call page_dir,$(2))/gradient$(call pass_suffix,$(1)).exr: $(call page_dir,$(2))/pass$(call previous,$(1)).exr $(wavelet_options) $(BIN)/wavelet
	$$(STAGE) wavelet$(1)$(call page_tag,$(2)) $(BIN)/wavelet $$< -o $$@ $(COMMON) $(WAVELET_OPTS)

ifeq ($(LAYOUT),warp)
$(call warp_of,$(1),$(2)): $(call page_dir,$(2))/gradient$(call pass_suffix,$(1)).exr $(OUT)/atlas.gltf $(if $(filter 1,$(1)),,$(call warp_of,$(call previous,$(1)),$(2))) $(relax_options) $(BIN)/relax
	$$(STAGE) relax$(1)$(call page_tag,$(2)) $(BIN)/relax $$< -o $$@ $(COMMON) --atlas $(OUT)/atlas.gltf --page $(2) --cell $(CELL) \
	  $(if $(filter 1,$(1)),,--previous $(call warp_of,$(call previous,$(1)),$(2))) $(RELAX_OPTS)
else
$(call warp_of,$(1),$(2)): $(call page_dir,$(2))/gradient$(call pass_suffix,$(1)).exr $(relax_options) $(BIN)/relax
	$$(STAGE) relax$(1)$(call page_tag,$(2)) $(BIN)/relax $$< -o $$@ $(COMMON) $(RELAX_OPTS)

$(call remapped,$(1),$(2)): $(call remap_input,$(1),$(2)) $(call warp_of,$(1),$(2)) $(remap_options) $(BIN)/remap
	$$(STAGE) remap$(1)$(call page_tag,$(2)) $(BIN)/remap $$(word 1,$$^) $$(word 2,$$^) -o $$@ $(COMMON) --page $(2) \
	  --report $(call page_dir,$(2))/remap$(1)-report.json $(REMAP_OPTS)
endif

$(call page_dir,$(2))/pass$(1).exr: $(call layout,$(1)) $(if $(filter warp,$(LAYOUT)),$(call warp_of,$(1),$(2))) $(bake_options) $(BIN)/bake
	$$(STAGE) bake-pass$(1)$(call page_tag,$(2)) $(BIN)/bake $$< -o $$@ $(COMMON) --page $(2) --effect direct --samples $(SAMPLES) $(call warp_flag,$(1),$(2)) $(BAKE_OPTS)
endef
$(foreach k,$(passes),$(foreach p,$(pages),$(eval $(call modification_pass,$(k),$(p)))))

# The other effect layers are baked once per page, on the final layout.
define effect_bake
$(call page_dir,$(2))/$(1).exr: $(final_layout) $(if $(filter warp,$(LAYOUT)),$(call warp_of,$(PASSES),$(2))) $(bake_options) $(BIN)/bake
	$$(STAGE) bake-$(1)$(call page_tag,$(2)) $(BIN)/bake $(final_layout) -o $$@ $(COMMON) --page $(2) --effect $(1) --samples $(SAMPLES) \
	  $(call warp_flag,$(PASSES),$(2)) $(BAKE_OPTS)
endef
$(foreach e,ao indirect,$(foreach p,$(pages),$(eval $(call effect_bake,$(e),$(p)))))

final_directs := $(call in_pages,pass$(PASSES).exr)
layers := $(final_directs) $(foreach e,$(filter-out direct,$(effects)),$(call in_pages,$(e).exr))
layer_flags := $(if $(filter direct,$(effects)),$(call each_page,--direct,pass$(PASSES).exr)) \
               $(if $(filter ao,$(effects)),$(call each_page,--ao,ao.exr)) \
               $(if $(filter indirect,$(effects)),$(call each_page,--indirect,indirect.exr))

$(OUT)/final.exr $(OUT)/final.gltf $(OUT)/final.glb &: $(layers) $(final_layout) $(final_warps) $(compose_options) $(BIN)/compose
	$(STAGE) compose $(BIN)/compose $(call each_page,-o,final.exr) $(COMMON) $(layer_flags) --seams $(final_layout) $(final_warp_flags) \
	  $(call each_page,--png,final.png) --scene-out $(OUT)/final.gltf --glb $(OUT)/final.glb $(COMPOSE_OPTS)

# The standard layout finished the same way (its direct light, pass 0): the
# left half of scripts/view.
$(OUT)/standard.exr $(OUT)/standard.gltf &: $(call in_pages,pass0.exr) $(OUT)/atlas.gltf $(compose_options) $(BIN)/compose
	$(STAGE) compose-standard $(BIN)/compose $(call each_page,-o,standard.exr) $(COMMON) $(call each_page,--direct,pass0.exr) \
	  --seams $(OUT)/atlas.gltf --scene-out $(OUT)/standard.gltf $(COMPOSE_OPTS)

# The pictures and the report read every page (their folders from atlas-report.json).
final_warp := $(firstword $(final_warps))
$(OUT)/pictures.stamp: $(OUT)/final.exr $(call in_pages,pass0.exr) $(final_layout) $(final_warps) $(pictures_options) $(BIN)/preview \
                       $(ROOT)/scripts/pictures
	CAMERA='$(CAMERA)' $(STAGE) preview $(ROOT)/scripts/pictures $(OUT) $(BIN) $(SCENE) $(final_layout) $(PASSES) $(final_warp)
	@touch $@

$(OUT)/report.json: $(OUT)/final.exr $(call in_pages,pass0.exr) $(final_directs) $(BIN)/evaluate $(BIN)/compose \
                    $(ROOT)/scripts/report.py
	$(STAGE) report python3 $(ROOT)/scripts/report.py $(OUT) $(BIN) $(SCENE) $(final_layout) $(firstword $(final_directs)) \
	  $(if $(final_warp),--warp $(final_warp)) > $@.tmp && mv $@.tmp $@
