# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
"""What the scripts run inside the paraview GUI share (gui_script.py, representation_script.py):
their work folder, and running their body so that the driver sees its record or its error."""

import json
import os
import traceback

WORKDIR = os.environ["HVR_GUI_WORKDIR"]


def run(main, record_name):
    """Runs main() and writes the record it returns as record_name in the work folder. The GUI's
    Python shell swallows exceptions, so an error goes to gui_error.txt, which the driver
    (hvrtest.run_gui_script) reads."""
    try:
        record = main()
        with open(os.path.join(WORKDIR, record_name), "w") as f:
            json.dump(record, f)
    except Exception:
        with open(os.path.join(WORKDIR, "gui_error.txt"), "w") as f:
            f.write(traceback.format_exc())
