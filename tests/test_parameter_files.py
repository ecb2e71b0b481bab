"""Every shipped parameter file runs, shortened to 200 steps, and its energy
account closes: over the second half of the shortened run the balance error
stays below 1 % (at the very start all energies are round-off small)."""

import glob
import math
import os

from grainfrac_testing import PARAMETER_FILES, check, history, run, summary

files = sorted(glob.glob(os.path.join(PARAMETER_FILES, "*.prm")) +
               glob.glob(os.path.join(PARAMETER_FILES, "*.json")))
check(len(files) >= 4, "found %d shipped parameter files" % len(files))
steps = 200
for name in files:
    _, output = run(name, ["Time stepping/Maximum number of steps=%d" % steps,
                           "Output/Solution interval=0"])
    s = summary(output)
    h = history(output)
    check(s["steps"] == steps, "%s ran %d steps" % (os.path.basename(name), steps))
    check(all(math.isfinite(v) for values in h.values() for v in values),
          "%s: history is finite" % os.path.basename(name))
    if "energy_balance_error" in h:
        rows = len(h["energy_balance_error"])
        error = max(abs(e) for e in h["energy_balance_error"][rows // 2:])
        check(error < 1e-2, "%s: energy balance error %.2e below 1 %%"
              % (os.path.basename(name), error))
