"""Readers for the files the fluidbed-mr stages write (docs/formats.md): recordings, map files and
mrsim outputs, as numpy arrays; commands `python3 -m fluidbed_mr.xdmf` (ParaView sidecars) and
`python3 -m fluidbed_mr.plot_diagnostics` (a run's diagnostics against time).

From the source tree: PYTHONPATH=python /usr/bin/python3 -c "import fluidbed_mr". Needs numpy and
h5py (matplotlib for the plots).
"""

from fluidbed_mr._h5 import FormatError
from fluidbed_mr.maps import Grid, MapFile, VelocityMap, load_map, open_maps
from fluidbed_mr.mrsim import MrsimOutput, open_mrsim
from fluidbed_mr.recording import Frame, GasFrame, GasGrid, Recording, open_recording

__all__ = ["FormatError", "Frame", "GasFrame", "GasGrid", "Grid", "MapFile", "MrsimOutput", "Recording", "VelocityMap", "load_map",
           "open_maps", "open_mrsim", "open_recording"]
