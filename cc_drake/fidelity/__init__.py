"""Does our scene behave like the original's? Recordings, figures and the benchmark.

``cc-drake fidelity`` runs a recording's plans under its factor sets on our scene and
compares frame by frame (:func:`run_fidelity`); the shared recording of the original
CausalWorld scene ships in ``recordings/``.
"""

from cc_drake.fidelity.metrics import TARGETS, fidelity_figures
from cc_drake.fidelity.recording import DEFAULT_RECORDING, Recording, load_recording
from cc_drake.fidelity.run import FidelityReport, format_fidelity, replay_recording, run_fidelity

__all__ = [
    "DEFAULT_RECORDING",
    "TARGETS",
    "FidelityReport",
    "Recording",
    "fidelity_figures",
    "format_fidelity",
    "load_recording",
    "replay_recording",
    "run_fidelity",
]
