"""Driver's seat-track vertical acceleration: sedan-hem against sedan-rubber.

The same car with a hydraulic engine mount (sedan-hem, 14 DOF) and with that
mount's main rubber only (sedan-rubber, 13 DOF); one panel per road input
(unit vertical road displacement under that wheel), magnitude in
(m/s^2)/m, refined peaks marked. Writes a PNG:

    python seat_track_hem_vs_rubber.py seat_track.png
"""

from __future__ import annotations

import argparse

import matplotlib

matplotlib.use("Agg")  # files only, no display needed

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import shake  # noqa: E402

SEAT = "accel:seat.driver"
BAND = shake.DEFAULT_PEAK_BAND_HZ


def plot(out: str, frequency_hz: np.ndarray) -> None:
    """Plot both models' seat-track response per input and save it to ``out``."""
    models = [shake.Model.example("sedan-rubber"), shake.Model.example("sedan-hem")]
    responses = [m.frequency_response(frequency_hz) for m in models]
    inputs = responses[0].input_names
    fig, axes = plt.subplots(2, 2, sharex=True, sharey=True, figsize=(10, 6.5))
    for ax, wheel in zip(axes.flat, inputs):
        for model, r, style, dy in zip(models, responses, ("--", "-"), (4, -12)):
            j = r.input_names.index(wheel)
            (line,) = ax.plot(
                r.frequency_hz, np.abs(r.response(SEAT)[:, j]), style, label=model.name
            )
            p = r.peak(SEAT, wheel, band=BAND)
            ax.plot(p.frequency_hz, p.magnitude, "o", color=line.get_color())
            ax.annotate(
                f"{p.magnitude:.0f} @ {p.frequency_hz:.2f} Hz",
                (p.frequency_hz, p.magnitude),
                textcoords="offset points",
                xytext=(6, dy),
                fontsize=8,
                color=line.get_color(),
            )
        ax.set_title(f"road input under {wheel}")
        ax.grid(True, alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("frequency (Hz)")
    for ax in axes[:, 0]:
        ax.set_ylabel("|seat-track accel.| ((m/s$^2$)/m)")
    axes.flat[0].legend()
    fig.suptitle("Driver's seat-track vertical acceleration: hydraulic vs rubber engine mount")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default="seat_track_hem_vs_rubber.png", help="PNG to write")
    parser.add_argument("--step", type=float, default=0.01, help="frequency step, Hz")
    args = parser.parse_args(argv)
    plot(args.out, np.arange(0.5, 30.0 + args.step / 2, args.step))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
