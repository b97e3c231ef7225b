"""Guidance, navigation and control of a guided drop (docs/guidance.md), compiled to run
inside the flight kernels (`ramair.mission.flight`, `ramair.mission.reduced`).

One module for each part, each behind a declared interface:

- `layout`: the shared parameters (GUIDANCE_PARAMS: navigation, estimator, controller,
  actuators, what the canopy knows of its glide and the forecast) and the per-drop
  guidance state (GUIDANCE_STATE), the phases, and LAW_SIGNATURE — the one call every
  guidance law answers;
- `navigation`: the navigation solution (the true state, an oracle, or GNSS fixes);
- `estimator`: the onboard wind estimator and the wind the guidance flies by;
- `glide`: what the guidance knows of its canopy's glide (tables, not the plant);
- `control`: the turn-rate loop and the actuators, shared by the laws;
- `laws`: the guidance laws, one module each, found by name in one registry
  (`ramair.mission.gnc.laws.law`); each has its own parameters and is compiled on its
  own, then passed to the flight kernel, so that an edit to one law recompiles that law
  alone.

Data flows one way: a law reads the navigation solution and the wind estimate and sets the
brakes through `control`; nothing here reads the drop's true air.
"""
