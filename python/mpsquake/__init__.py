"""mpsquake from Python: MPS simulations of elastic solids (earthquake
response, slope collapse), driven from scripts.

    import mpsquake
    sim = mpsquake.Simulation("cases/column-1d.toml", threads=1,
                              overrides={"lattice.D": 4, "run.duration_s": 1.0})
    while sim.step(1000):
        ux = sim.ux            # a read-only view, valid until the next step
    rec = sim.receivers()      # t [S], acc/vel/disp [S, R, 2] (copies)

The compiled part is mpsquake._core (sim/python/module.cpp); this package
re-exports it. Campaigns and calibration: mpsquake.campaign,
mpsquake.campaign_samples, mpsquake.calibrate (docs/campaigns.md,
docs/calibration.md).
Documentation: docs/python.md.
"""
from ._core import (  # noqa: F401
    SceneError,
    Scene,
    Simulation,
    load_scene,
    scene_from_dict,
    scene_to_toml,
    campaign,
    campaign_samples,
    calibrate,
    __version__,
)

for _c in (SceneError, Scene, Simulation):  # shown as mpsquake.X, not mpsquake._core.X
    _c.__module__ = "mpsquake"
del _c

__all__ = ["SceneError", "Scene", "Simulation", "load_scene", "scene_from_dict",
           "scene_to_toml", "campaign", "campaign_samples", "calibrate", "__version__"]
