"""How distinct each liquid case's spectral peak is: the probe pair's cross-spectrum as the
campaign takes it (one FFT over the record after the start-up, the probes of summary.json's
pair 2-3), its peak in (0, 2 kHz], and that peak over the band's median and over the highest
value more than one bin away.  Run from the repository root; needs the (uncommitted) probe files.

    python results/dx0.3mm/peak_prominence.py > results/dx0.3mm/peak_prominence.txt
    python results/dx0.3mm/peak_prominence.py AL1M6 | tail -n +2 >> results/dx0.3mm/peak_prominence.txt

(the second form for a case run later, when the earlier cases' probe files are gone).
"""
import sys
import json
from pathlib import Path

import numpy as np
import xarray as xr
from scipy import signal

STUDY = Path("results/dx0.3mm/study")
print("case  f_peak[Hz]  peak/median  peak/next(>1 bin away)  next at [Hz]")
for case in sys.argv[1:] or ("PL4", "PL6", "PL8", "AL2M4", "AL2M5", "AL2M6"):
    probes = xr.open_dataset(STUDY / case / f"{case}.nc")
    summary = json.loads((STUDY / case / "summary.json").read_text())
    t = probes.time.values
    kept = t >= summary["start_up_s"]
    x, y = probes.liquid.values[kept, 2], probes.liquid.values[kept, 3]
    f, csd = signal.csd(x, y, fs=1.0 / (t[1] - t[0]), nperseg=len(x))
    mag = np.abs(csd)
    band = (f > 0) & (f <= 2000.0)
    i = int(np.argmax(np.where(band, mag, 0.0)))
    away = band & (np.abs(f - f[i]) > 1.5 * (f[1] - f[0]))
    j = int(np.argmax(np.where(away, mag, 0.0)))
    print(f"{case:6s}{f[i]:9.0f}{mag[i] / np.median(mag[band]):12.1f}{mag[i] / mag[j]:18.2f}{f[j]:18.0f}")
