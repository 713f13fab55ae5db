# The study of Zappon et al. (residual variability, anatomy, conductivity, electrodes) on
# one heart-torso model, as GNU Make rules: one `ecgtwin` call per rule, every output
# written atomically by the verb, so `make -j2` is safe, a second `make` does nothing and
# deleting one variant's file rebuilds only what depends on it. Usage (docs/pipeline.md):
#
#   make -f pipelines/study.mk MODEL=model.vtu OUT=study ECGTWIN=build/apps/ecgtwin -j2
#
# Targets: all (default: every experiment and the report), reference, residual, twin, anatomy,
# conductivity, electrodes, report, clean.
.DELETE_ON_ERROR:
.SUFFIXES:
SHELL := /bin/bash

PIPELINES := $(patsubst %/,%,$(dir $(lastword $(MAKEFILE_LIST))))
ECGTWIN ?= ecgtwin
PYTHON ?= /usr/bin/python3
MODEL ?= model.vtu
STIMULI ?= $(MODEL:.vtu=_stimuli.json)
OUT ?= study
SHARED ?= ../shared
# One BLAS thread per job (make -j runs jobs in parallel), as Snakemake does: the lead
# weights then come out bit-identical from both pipelines.
OPENBLAS_NUM_THREADS ?= 1
export OPENBLAS_NUM_THREADS
# Transparent huge pages for malloc (glibc >= 2.35 reads it at start-up; older glibc ignores
# it): the large arrays of lead fields, AMG set-up, remesh and Eikonal then fault in 2 MiB
# pages, 22-34 % less CPU on a lead-field call, outputs byte-identical
# (docs/forward_leadfield.md). The binary turns it on by itself when GLIBC_TUNABLES has
# no hugetlb entry; exported here so that every call's JSON records it.
# HUGE_PAGES=glibc.malloc.hugetlb=0 turns it off.
HUGE_PAGES ?= glibc.malloc.hugetlb=1
ifneq ($(HUGE_PAGES),)
export GLIBC_TUNABLES := $(if $(GLIBC_TUNABLES),$(GLIBC_TUNABLES):)$(HUGE_PAGES)
endif
# Extra eikonal flags. UNREACHED=fill: active nodes no stimulus reaches (the few-node
# endocardial islands of the generated sample anatomies) take the time of the nearest
# reached node (pipelines/fill_unreached.py); default: eikonal refuses them.
EIKONAL_FLAGS ?=
UNREACHED ?= refuse
# Source-model parameters (docs/source_model.md; calibrated ones from `ecgtwin calibrate`,
# docs/calibration.md): CV=cv.json for every `eikonal`, AP=ap.json for every `ecg` and
# `bspm`; empty = the verbs' defaults.
CV ?=
AP ?=
# Extra `leadfield` flags for every lead-field call (e.g. --solver-tol 1e-6: docs/paper_resolution.md
# gives the ECG error and the time it saves); empty: the verb's defaults.
LEADFIELD_FLAGS ?=
CV_FLAGS := $(if $(CV),--cv $(CV))
ECG_FLAGS := $(if $(AP),--ap $(AP))
# $(call activation,TARGET,MESH,STIMULI): the rule's recipe lines.
ifeq ($(UNREACHED),fill)
activation = $(ECGTWIN) eikonal $2 --stimuli $3 $(CV_FLAGS) $(EIKONAL_FLAGS) --allow-unreached -o $(1:.vtu=_eikonal.vtu) -q\
  && $(PYTHON) $(PIPELINES)/fill_unreached.py $(1:.vtu=_eikonal.vtu) -o $1
else
activation = $(ECGTWIN) eikonal $2 --stimuli $3 $(CV_FLAGS) $(EIKONAL_FLAGS) -o $1 -q
endif
# Reduced runs (tests): SUBSET=N keeps the first N variants of each experiment.
SUBSET ?=
pick = $(if $(SUBSET),$(wordlist 1,$(SUBSET),$1),$1)

REF := $(OUT)/reference
R := $(OUT)/residual
A := $(OUT)/anatomy
C := $(OUT)/conductivity
E := $(OUT)/electrodes
REPORT := $(OUT)/report/report.html

.PHONY: all reference residual twin anatomy conductivity electrodes report clean
# `all` is the default goal; its prerequisites are listed below LF_GROUP's definition.
.DEFAULT_GOAL := all

# ---- reference: skin coordinates, standard electrodes, activation, lead weights, ECG ----
$(REF)/utc.vtp: $(MODEL)
	@mkdir -p $(@D)
	$(ECGTWIN) utc $(MODEL) -o $@ -q
$(REF)/electrodes.json: $(REF)/utc.vtp
	$(ECGTWIN) electrodes $< -o $@ -q
$(REF)/activation.vtu: $(MODEL) $(STIMULI) $(CV)
	@mkdir -p $(@D)
	$(call activation,$@,$(MODEL),$(STIMULI))
$(REF)/ecg.csv: $(REF)/lf.json $(REF)/activation.vtu $(AP)
	$(ECGTWIN) ecg --weights $< --activation $(REF)/activation.vtu $(ECG_FLAGS) -o $@ -q
# Body-surface potential maps at the R peak of II and the S peak of V4 (`ecgtwin bspm`:
# direct forward solves on every skin node).
BSPM := $(REF)/bspm.vtp
$(REF)/bspm.vtp: $(MODEL) $(REF)/lf.json $(REF)/activation.vtu $(AP)
	$(ECGTWIN) bspm $(MODEL) --weights $(REF)/lf.json --activation $(REF)/activation.vtu $(ECG_FLAGS) --at II:max --at V4:min -o $@ -q
reference: $(REF)/ecg.csv $(BSPM)

# ---- residual variability of the shared recordings (beats) ----
RECORDS ?= $(sort $(wildcard $(SHARED)/data/ecg/*/*.hea))
RECORD_NAMES := $(call pick,$(notdir $(RECORDS:.hea=)))
ifeq ($(strip $(RECORDS)),)
R_NOT_RUN := no recordings under $(SHARED)/data/ecg (set SHARED=...)
$(info study: residual variability not run: $(R_NOT_RUN))
endif
define residual_rule
$(R)/$(notdir $(1:.hea=))/beats.json $(R)/$(notdir $(1:.hea=))/mean.csv $(R)/$(notdir $(1:.hea=))/envelope.csv &: $(1)
	@mkdir -p $$(@D)
	$$(ECGTWIN) beats $(1) -o $(R)/$(notdir $(1:.hea=))/beats.json --mean $(R)/$(notdir $(1:.hea=))/mean.csv --envelope $(R)/$(notdir $(1:.hea=))/envelope.csv -q
endef
$(foreach r,$(RECORDS),$(if $(filter $(notdir $(r:.hea=)),$(RECORD_NAMES)),$(eval $(call residual_rule,$r))))
R_FILES := $(foreach n,$(RECORD_NAMES),$(R)/$n/beats.json $(R)/$n/mean.csv $(R)/$n/envelope.csv)
residual: $(R_FILES)

# ---- conductivity: six tissue removals (the tissue gets the torso conductivity) ----
TISSUES ?= blood lungs liver bone fat skin
REMOVE_blood := lv_blood rv_blood la_blood ra_blood
C_TISSUES := $(call pick,$(TISSUES))
C_LFS := $(foreach t,$(C_TISSUES),$(C)/lf/$t.json)
C_ECGS := $(foreach t,$(C_TISSUES),$(C)/ecg/$t.csv)
$(C)/lf/%.json: $(MODEL) $(REF)/electrodes.json
	@mkdir -p $(@D)
	$(ECGTWIN) leadfield $(MODEL) $(LEADFIELD_FLAGS) --electrodes $(REF)/electrodes.json $(foreach t,$(or $(REMOVE_$*),$*),--remove-tissue $t) -o $@ -q
$(C)/ecg/%.csv: $(C)/lf/%.json $(REF)/activation.vtu
	@mkdir -p $(@D)
	$(ECGTWIN) ecg --weights $< --activation $(REF)/activation.vtu $(ECG_FLAGS) -o $@ -q
$(C)/metrics.csv: $(REF)/ecg.csv $(C_ECGS)
	$(ECGTWIN) compare $^ -o $@ -q
conductivity: $(C_LFS) $(C)/metrics.csv

# ---- electrode placement: every perturbation of the electrodes ----
# STEPS per direction: +-20% SI and +-10% circumferential in STEPS steps, V1-V4 up by 10%.
# By default only the precordial electrodes move, so that each precordial lead changes only
# through its own electrode (the findings attribute lead Vi to electrode Vi). PERTURB_ONLY=
# moves all nine; R, L and F then leave the torso band under +-20% SI and are placed at the
# band's end with a warning (docs/coords.md).
STEPS ?= 2
PERTURB_ONLY ?= V1,V2,V3,V4,V5,V6
fmt_ids = $(shell awk 'BEGIN{for(k=1;k<=$(1);k++){d=$(2)*k/$(1); printf "$(3)+%.3f ", d; if ("$(4)"=="") printf "$(3)-%.3f ", d}}')
E_IDS := $(call pick,$(sort $(call fmt_ids,$(STEPS),0.2,si) $(call fmt_ids,$(STEPS),0.1,circ) $(call fmt_ids,$(STEPS),0.1,v1v4up,up)))
E_SETS := $(foreach i,$(E_IDS),$(E)/sets/$i.json)
E_LFS := $(foreach i,$(E_IDS),$(E)/lf/$i.json)
E_ECGS := $(foreach i,$(E_IDS),$(E)/ecg/$i.csv)
# One call writes every perturbed set (staging, all/el_<id>.json) and the manifest; each
# variant's own file sets/<id>.json is re-placed from its staged layout by its own rule.
$(E)/all/manifest.json: $(REF)/utc.vtp
	@mkdir -p $(@D)
	$(ECGTWIN) electrodes $< -o $(E)/all/el.json --perturb --steps $(STEPS) $(if $(PERTURB_ONLY),--perturb-only $(PERTURB_ONLY)) --manifest $@ -q
$(E)/sets/%.json: $(E)/all/manifest.json $(REF)/utc.vtp
	@mkdir -p $(@D)
	$(ECGTWIN) electrodes $(REF)/utc.vtp --layout $(E)/all/el_$*.json -o $@ -q
# The reference's lead weights and every perturbed set's from ONE `leadfield` call (one
# assembly, one factorisation; `--set ELECTRODES LF` per set), byte for byte the files of
# one call per set. A grouped target: the call runs once for all of them, and a missing
# or outdated one reruns it (rewriting all, so the ECGs of every set follow). The verb
# writes all or none of them.
LF_GROUP := $(REF)/lf.json $(E_LFS)
# The reference's lead-field call (with the 10 electrode sets: the longest single call,
# about 14 % of the study's CPU at the paper's size) first: make -j starts prerequisites
# in the order listed, so it runs beside the other experiments instead of alone at the end.
all: $(LF_GROUP) report
$(LF_GROUP) &: $(MODEL) $(REF)/electrodes.json $(E_SETS)
	@mkdir -p $(E)/lf
	$(ECGTWIN) leadfield $(MODEL) $(LEADFIELD_FLAGS) --electrodes $(REF)/electrodes.json $(foreach i,$(E_IDS),--set $(E)/sets/$i.json $(E)/lf/$i.json) -o $(REF)/lf.json -q
# Every reader of one of them depends on all of them, so that Make looks at the whole
# group before it calls a reader up to date: a deleted set then reruns the call and every
# reader in the same run (GNU Make 4.3 otherwise settles the readers of the other files
# before the call rewrites them, and only a second make would rebuild those).
$(REF)/ecg.csv $(BSPM) $(E_ECGS): $(LF_GROUP)
$(E)/ecg/%.csv: $(E)/lf/%.json $(REF)/activation.vtu
	@mkdir -p $(@D)
	$(ECGTWIN) ecg --weights $< --activation $(REF)/activation.vtu $(ECG_FLAGS) -o $@ -q
$(E)/metrics.csv: $(REF)/ecg.csv $(E_ECGS)
	$(ECGTWIN) compare $^ -o $@ -q
electrodes: $(E_SETS) $(E_LFS) $(E)/metrics.csv

# ---- the twin against a recording: the reference ECG beside the subject's mean beat ----
# FIT_RECORD: a WFDB .hea (default the recording the sample models are calibrated to,
# docs/calibration.md); its mean beat (`beats`), and the fit report of the reference's
# parameters against it (`calibrate` with no evaluation: the same lead weights, stimuli,
# cv and ap). Empty: left out.
FIT_RECORD ?= $(wildcard $(SHARED)/data/ecg/cinc2021/HR06004.hea)
TWIN := $(OUT)/twin
ifneq ($(strip $(FIT_RECORD)),)
T_FILES := $(TWIN)/beat.csv $(TWIN)/fit.json $(TWIN)/ecg.csv
$(TWIN)/beats.json $(TWIN)/beat.csv &: $(FIT_RECORD)
	@mkdir -p $(@D)
	$(ECGTWIN) beats $(FIT_RECORD) -o $(TWIN)/beats.json --mean $(TWIN)/beat.csv -q
$(TWIN)/fit.json $(TWIN)/ecg.csv &: $(MODEL) $(LF_GROUP) $(TWIN)/beat.csv $(STIMULI) $(CV) $(AP)
	$(ECGTWIN) calibrate $(MODEL) --weights $(REF)/lf.json --beat $(TWIN)/beat.csv --stimuli $(STIMULI) $(CV_FLAGS) $(ECG_FLAGS) \
	  --fixed-sites --activation-evaluations 0 --repolarisation-evaluations 0 --out-stimuli $(TWIN)/stimuli.json \
	  --out-cv $(TWIN)/cv.json --out-ap $(TWIN)/ap.json --out-ecg $(TWIN)/ecg.csv -o $(TWIN)/fit.json -q
else
T_FILES :=
T_NOT_RUN := no recording to compare with (FIT_RECORD= is empty or $(SHARED)/data/ecg/cinc2021/HR06004.hea is absent)
endif
twin: $(T_FILES)

include $(PIPELINES)/anatomy.mk
# For the whole study the inputs of the reference's lead-field call (utc, the electrodes and
# the 10 sets: seconds of work) are made with the included plan fragments, while `halo`
# runs: GNU make remakes included files first, so after its restart that call, listed
# first in `all`, is ready and starts first. (A target whose inputs were made during a pass
# over the goals starts only on the next pass, after every ready target listed later.)
ifeq ($(filter-out all,$(or $(MAKECMDGOALS),all)),)
$(E)/sets_ready.mk: $(REF)/electrodes.json $(E_SETS)
	@echo "# the inputs of the reference's lead-field call are made" > $@
include $(E)/sets_ready.mk
endif
include $(PIPELINES)/gsa.mk

# ---- figures and the HTML page ----
REPORT_INPUTS := $(REF)/ecg.csv $(BSPM) $(C)/metrics.csv $(E)/metrics.csv $(E)/all/manifest.json \
  $(R_FILES) $(T_FILES) $(A_REPORT_INPUTS) $(PIPELINES)/report.py $(PIPELINES)/findings.py $(PIPELINES)/figures.py $(PIPELINES)/studyio.py
# The reasons of the experiments this run leaves out, stated in the report.
NOT_RUN_FLAGS = $(if $(A_NOT_RUN),--not-run 'anatomy=$(A_NOT_RUN)') $(if $(R_NOT_RUN),--not-run 'residual=$(R_NOT_RUN)') \
  $(if $(T_NOT_RUN),--not-run 'twin=$(T_NOT_RUN)')
$(REPORT): $(REPORT_INPUTS)
	@mkdir -p $(@D)
	$(PYTHON) $(PIPELINES)/report.py --study $(OUT) --model $(MODEL) $(NOT_RUN_FLAGS) -o $@
	@echo "study: report $(abspath $@)"
report: $(REPORT)

clean:
	rm -rf $(OUT)
