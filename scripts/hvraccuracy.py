# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""The one definition of image error that `make bench-accuracy` and the accuracy tests use.

Images are the raw float RGBA that hvr-render and hvr-reference write with --output-raw (rows
bottom up). Errors are over the RGB channels of the visible pixels, those where the reference's
alpha exceeds 1e-3 (so render with a transparent background, --background 0,0,0,0), in 8-bit
units: a difference of 1 is one step of 1/255. PSNR is 20 log10(255 / RMSE). Pixels the reference
did not integrate (NaN, from hvr-reference --pixels) are left out."""

import math
import argparse
import os

import numpy as np

VISIBLE_ALPHA = 1e-3


def read_rgba(path, width, height):
    """The image as an array of height x width x 4 doubles, row 0 at the bottom."""
    data = np.fromfile(path, dtype="<f4")
    if data.size != width * height * 4:
        raise ValueError("%s holds %d floats, not %dx%dx4" % (path, data.size, width, height))
    return data.reshape(height, width, 4).astype(np.float64)


def visible(reference):
    return np.isfinite(reference[..., 3]) & (reference[..., 3] > VISIBLE_ALPHA)


def errors(image, reference):
    """RMSE, max error and PSNR of image against reference, and the number of visible pixels."""
    mask = visible(reference)
    count = int(mask.sum())
    if count == 0:
        raise ValueError("the reference has no visible pixel")
    d = 255.0 * (image[mask][:, :3] - reference[mask][:, :3])
    rmse = float(np.sqrt(np.mean(d * d)))
    return {
        "rmse": rmse,
        "max": float(np.abs(d).max()),
        "psnr": 20.0 * math.log10(255.0 / rmse) if rmse > 0 else float("inf"),
        "visible_pixels": count,
    }


SOURCE_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def benchmark_parser(doc):
    """The argument parser of a benchmark script: its docstring as the help, and --build
    (default: the source tree's build folder)."""
    p = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default=os.path.join(SOURCE_ROOT, "build"))
    return p


def build_data_dir(build):
    """The data folder a build was configured with (HVR_DATA_DIR in its CMakeCache.txt), where
    the benchmarks find the data sets; the source tree's .cache/data when it does not say."""
    found = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), ".cache",
                         "data")
    with open(os.path.join(build, "CMakeCache.txt")) as f:
        for line in f:
            if line.startswith("HVR_DATA_DIR:"):
                found = line.split("=", 1)[1].strip()
    return found
