"""leobt: behavior trees for packing long linear elastic objects (LEOs) with two robot arms.

The method is Ma et al., "Action Planning for Packing Long Linear Elastic Objects into Compact
Boxes with Bimanual Robotic Manipulation". Units are SI inside the code; names ending in ``_mm``
carry millimetres (CLI specs and reports follow the paper's mm).
"""

__version__ = "0.1.0"
