"""Estimation from rig data: whole-record FRFs and coherence (:mod:`.frf`), static parameters,
derived FRFs, suspension network and tyre fits."""
