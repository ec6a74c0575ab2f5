# inerter: `make demo` runs the whole pipeline on shipped data; `make test` runs the suite.
PY      := .venv/bin/python
INERTER := .venv/bin/inerter
export OPENBLAS_NUM_THREADS := 1
export OMP_NUM_THREADS := 1
export MKL_NUM_THREADS := 1

.PHONY: demo test bench lint clean venv
venv: .venv/.stamp

.venv/.stamp: pyproject.toml
	python3 -m venv .venv
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e '.[dev]'
	touch $@

test: .venv/.stamp
	INERTER_NO_PROGRESS=1 MPLBACKEND=Agg $(PY) -m pytest -q -p no:cacheprovider -n 2 --dist loadfile

lint: .venv/.stamp
	$(PY) -m ruff check inerter cli tests bench

bench: .venv/.stamp
	for f in bench/bench_*.py; do echo "== $$f"; $(PY) $$f || exit 1; done

# ---- the pipeline, as file targets (only what changed is rebuilt) ----
RESULTS := results
PLOTS   := $(RESULTS)/plots

$(RESULTS)/sdof.h5: .venv/.stamp
	@mkdir -p $(RESULTS)
	$(INERTER) sdof --mass 100 --stiffness 20000 --damping 1000 --inertance 0,60,120 \
	    --plots $(PLOTS)/sdof -o $@ --force

DEMO_TARGETS := $(RESULTS)/sdof.h5

RIG_CSV := tests/fixtures/rig_csv
$(RESULTS)/rig_import.h5: .venv/.stamp $(RIG_CSV)/rig_import.yaml $(RIG_CSV)/heave_20.csv $(RIG_CSV)/warp_4.csv
	@mkdir -p $(RESULTS)
	$(INERTER) rig import $(RIG_CSV)/rig_import.yaml --plots $(PLOTS)/rig_import -o $@ --force

DEMO_TARGETS += $(RESULTS)/rig_import.h5

# ---- virtual rig + estimate (chapters 4-5): shipped session -> parameter sets per setup ----
RIG_SESSION ?= rig_data/thesis_session.h5
$(RESULTS)/params.h5: .venv/.stamp configs/estimate/thesis.yaml $(RIG_SESSION)
	@mkdir -p $(RESULTS)
	$(INERTER) estimate configs/estimate/thesis.yaml $(RIG_SESSION) --plots $(PLOTS)/estimate -o $@ --force

DEMO_TARGETS += $(RESULTS)/params.h5

# the virtual rig itself (~1 min); `make rig-data` regenerates the shipped session
$(RESULTS)/rig_sim.h5: .venv/.stamp configs/rig/thesis_session.yaml
	@mkdir -p $(RESULTS)
	$(INERTER) rig simulate configs/rig/thesis_session.yaml -o $@ --force

.PHONY: rig-data
rig-data: .venv/.stamp
	$(INERTER) rig simulate configs/rig/thesis_session.yaml -o $(RIG_SESSION) --force

# ---- validate + refine (chapter 5.5): a session whose truth has the exponential tyre, declared linear ----
REFINE_SESSION ?= rig_data/refine_demo.h5
REFINE_CONFIG  ?= configs/refine/demo.yaml
$(RESULTS)/declared.h5: .venv/.stamp $(REFINE_CONFIG) $(REFINE_SESSION)
	@mkdir -p $(RESULTS)
	$(INERTER) estimate $(REFINE_SESSION) --layout type1 --tyre linear -o $@ --force
$(RESULTS)/validation_before.h5: $(RESULTS)/declared.h5
	$(INERTER) validate $< $(REFINE_SESSION) --band 0.5,20 --plots $(PLOTS)/validate_before -o $@ --force
$(RESULTS)/refined.h5: .venv/.stamp $(REFINE_CONFIG) $(REFINE_SESSION)
	@mkdir -p $(RESULTS)
	$(INERTER) refine $(REFINE_CONFIG) $(REFINE_SESSION) --plots $(PLOTS)/refine -o $@ --force
$(RESULTS)/validation_after.h5: $(RESULTS)/refined.h5 $(RESULTS)/validation_before.h5
	$(INERTER) validate $< $(REFINE_SESSION) --band 0.5,20 --plots $(PLOTS)/validate_after -o $@ --force

DEMO_TARGETS += $(RESULTS)/validation_before.h5 $(RESULTS)/refined.h5 $(RESULTS)/validation_after.h5

.PHONY: refine-data
refine-data: .venv/.stamp
	$(INERTER) rig simulate configs/rig/refine_demo.yaml -o $(REFINE_SESSION) --force

# ---- lap time (chapter 6): QSS of the generic car on the shipped Bahrain-like circuit ----
LTS_CONFIG ?= configs/lts/demo_bahrain_qss.yaml
$(RESULTS)/lap_qss.h5: .venv/.stamp $(LTS_CONFIG) configs/cars/generic_formula.yaml tracks/bahrain.yaml
	@mkdir -p $(RESULTS)
	$(INERTER) lts $(LTS_CONFIG) --plots $(PLOTS)/lts -o $@ --force

DEMO_TARGETS += $(RESULTS)/lap_qss.h5

# ---- transient lap (MLOA, thesis sec. 6.4) driven by the estimated ride model (about 1.5 minutes);
# a lap that does not converge exits 1 but is saved (best lap, converged=false) ----
MLOA_CONFIG ?= configs/lts/demo_bahrain_mloa.yaml
MLOA_PARAMS ?= $(RESULTS)/params.h5
$(RESULTS)/lap_mloa.h5: .venv/.stamp $(MLOA_CONFIG) $(MLOA_PARAMS) configs/cars/generic_formula.yaml tracks/bahrain.yaml
	@mkdir -p $(RESULTS)
	$(INERTER) lts $(MLOA_CONFIG) --params $(MLOA_PARAMS) --plots $(PLOTS)/lts_mloa -o $@ --force \
	    || [ $$? -eq 1 ]

DEMO_TARGETS += $(RESULTS)/lap_mloa.h5

# ---- qss-ride (docs/lts.md): the QSS on the expected grip and aero of a rough road, seen through the
# refined model's suspension (the lap method of the decide demo) ----
RIDE_PARAMS ?= $(RESULTS)/refined.h5
LTS_RIDE_CONFIG ?= configs/lts/demo_bahrain_qss_ride.yaml
$(RESULTS)/lap_qss_ride.h5: .venv/.stamp $(LTS_RIDE_CONFIG) $(RIDE_PARAMS) configs/cars/generic_formula.yaml tracks/bahrain.yaml
	@mkdir -p $(RESULTS)
	$(INERTER) lts $(LTS_RIDE_CONFIG) --params $(RIDE_PARAMS) --plots $(PLOTS)/lts_ride -o $@ --force

DEMO_TARGETS += $(RESULTS)/lap_qss_ride.h5

# ---- the generic high-downforce (F1-class) car of issue #5 on the same circuit: QSS and qss-ride
# (ISO B road) with its own suspension (docs/lts.md, "The generic high-downforce car") ----
HDF_CAR = configs/cars/generic_high_downforce.yaml configs/cars/generic_high_downforce_ride.yaml
$(RESULTS)/lap_hdf_qss.h5: .venv/.stamp configs/lts/generic_hdf_bahrain_qss.yaml $(HDF_CAR) tracks/bahrain.yaml
	@mkdir -p $(RESULTS)
	$(INERTER) lts configs/lts/generic_hdf_bahrain_qss.yaml --plots $(PLOTS)/lts_hdf -o $@ --force
$(RESULTS)/lap_hdf_qss_ride.h5: .venv/.stamp configs/lts/generic_hdf_bahrain_qss_ride.yaml $(HDF_CAR) tracks/bahrain.yaml
	@mkdir -p $(RESULTS)
	$(INERTER) lts configs/lts/generic_hdf_bahrain_qss_ride.yaml -o $@ --force

$(RESULTS)/lap_hdf_mloa.h5: .venv/.stamp configs/lts/generic_hdf_bahrain_mloa.yaml $(HDF_CAR) tracks/bahrain.yaml
	@mkdir -p $(RESULTS)
	$(INERTER) lts configs/lts/generic_hdf_bahrain_mloa.yaml --plots $(PLOTS)/lts_hdf_mloa -o $@ --force \
	    || [ $$? -eq 1 ]

DEMO_TARGETS += $(RESULTS)/lap_hdf_qss.h5 $(RESULTS)/lap_hdf_qss_ride.h5 $(RESULTS)/lap_hdf_mloa.h5

# ---- optimise + decide (chapter 7): the refined model -> Pareto sets -> lap times (qss-ride) ----
OPT_PARAMS    ?= $(RESULTS)/refined.h5
OPT_CONFIG    ?= configs/optimise/demo.yaml
DECIDE_CONFIG ?= configs/decide/demo.yaml

$(RESULTS)/pareto.h5: $(OPT_PARAMS) $(OPT_CONFIG)
	$(INERTER) optimise $(OPT_CONFIG) --params $(OPT_PARAMS) --plots $(PLOTS)/optimise -o $@ --force

$(RESULTS)/decision.h5: $(RESULTS)/pareto.h5 $(DECIDE_CONFIG)
	$(INERTER) decide $(DECIDE_CONFIG) $(RESULTS)/pareto.h5 --plots $(PLOTS)/decide -o $@ --force

DEMO_TARGETS += $(RESULTS)/pareto.h5 $(RESULTS)/decision.h5

demo: .venv/.stamp $(DEMO_TARGETS)
	@echo "demo results in $(RESULTS)/, plots in $(PLOTS)/"

clean:
	rm -rf $(RESULTS)
