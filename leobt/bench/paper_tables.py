"""The paper's result tables, transcribed: geometry estimates and packing similarity.

``ACCURACY``: "Accuracy of geometric property estimation", length and width as % of ground
truth, mean ± sd over 10 measurements. ``SIMILARITY``: "performance of the method in packing
tasks", the mean μ (mm) and variance σ² (mm²) of D and its 3-σ interval (%).
"""

from __future__ import annotations

ACCURACY: dict[str, tuple[float, float, float, float]] = {
    # object: (length %, ± sd, width %, ± sd)
    "PEF-558": (98.08, 1.68, 93.16, 6.32),
    "PEF-600": (97.73, 1.23, 93.95, 4.74),
    "PEF-830": (98.41, 1.00, 91.05, 4.47),
    "PEF-972": (98.80, 0.81, 91.58, 5.26),
    "PUF-558": (97.83, 1.67, 91.34, 7.33),
    "PUF-600": (97.77, 1.60, 96.11, 6.07),
    "PUF-830": (98.46, 1.22, 98.08, 5.02),
    "PUF-972": (98.91, 0.83, 98.67, 6.10),
    "SCF-558": (97.80, 1.16, 93.82, 5.59),
    "SCF-600": (98.18, 1.23, 88.82, 7.35),
    "SCF-830": (98.83, 0.99, 87.65, 7.65),
    "SCF-972": (98.89, 0.85, 92.64, 6.47),
    "NL-600": (99.27, 1.90, 96.22, 3.16),
}

SIMILARITY: dict[str, tuple[float, float, float]] = {
    # object: (mean μ mm, variance σ² mm², 3-σ confidence interval %)
    "PEF-558": (17.5, 0.299, 99.79),
    "PEF-600": (18.0, 0.411, 99.84),
    "PEF-830": (18.1, 1.087, 99.87),
    "PEF-972": (18.5, 0.874, 99.42),
    "PUF-558": (12.7, 0.540, 97.48),
    "PUF-600": (15.1, 0.078, 98.61),
    "PUF-830": (16.0, 0.300, 97.85),
    "PUF-972": (15.1, 0.360, 98.03),
    "SCF-558": (19.2, 2.049, 99.64),
    "SCF-600": (19.6, 0.130, 99.73),
    "SCF-830": (17.0, 1.120, 98.89),
    "SCF-972": (20.3, 1.435, 99.85),
    "NL-600": (50.9, 1.984, 99.94),
}
