"""layout-opt: design and evaluation of accelerometer arrays for gyro-free inertial sensing."""

from .config.layout_file import load_layout
from .model import Layout, decoder, evaluate, evaluate_model, lower_bounds

__version__ = "0.1.0"

__all__ = ["Layout", "load_layout", "evaluate", "evaluate_model", "decoder", "lower_bounds", "__version__"]
