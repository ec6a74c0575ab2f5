"""PNG plots of a simulated lap (fig. 6-24 .. 6-33): line speed map, speed and gear, controls,
ride heights and aero, g-g-V, tyre loads and their spectra, slips."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from inerter.solver.ocp.lap import LapResult


def _first(h: dict, *names):
    for n in names:
        if n in h and np.size(h[n]) and np.any(np.isfinite(np.asarray(h[n], float))):
            return n, np.asarray(h[n], float)
    return None, None


def _legend(ax, **kw) -> None:
    """A legend when the axes have labelled lines (a lap without, e.g., controls has none)."""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(**kw)


def plot_lap(res: LapResult, outdir: Path) -> list[Path]:
    """Write the lap's PNG plots into ``outdir``; returns the files."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outdir.mkdir(parents=True, exist_ok=True)
    h = res.histories
    s = np.asarray(h["s"], float)
    v = np.asarray(h["v"], float)
    out = []

    def save(fig, name):
        p = outdir / name
        fig.tight_layout()
        fig.savefig(p, dpi=110)
        plt.close(fig)
        out.append(p)

    if res.line_xy is not None:  # fig. 6-25
        x, y = res.line_xy
        fig, ax = plt.subplots(figsize=(6, 5))
        sc = ax.scatter(x, y, c=v[: len(x)] * 3.6, s=4, cmap="viridis")
        fig.colorbar(sc, label="speed [km/h]")
        ax.set_aspect("equal")
        ax.set(xlabel="x [m]", ylabel="y [m]", title=f"{res.method}: lap {res.lap_time_s:.2f} s")
        save(fig, "line_speed.png")
    fig, ax = plt.subplots(figsize=(8, 3.5))  # fig. 6-26
    ax.plot(s, v * 3.6, "b-", lw=1)
    ax.set(xlabel="distance [m]", ylabel="speed [km/h]")
    _, gear = _first(h, "gear")
    if gear is not None:
        ax2 = ax.twinx()
        ax2.step(s, gear, "r-", lw=0.8, where="post")
        ax2.set_ylabel("gear")
    save(fig, "speed_gear.png")
    fig, ax = plt.subplots(figsize=(8, 3.5))  # fig. 6-24
    for key in ("u_tb", "throttle", "brake", "steer"):
        if key in h:
            ax.plot(s[: np.size(h[key])], np.asarray(h[key], float), lw=0.8, label=key)
    ax.set(xlabel="distance [m]", ylabel="control [-]")
    _legend(ax, loc="lower right")
    save(fig, "controls.png")
    fig, axs = plt.subplots(2, 1, figsize=(8, 5), sharex=True)  # fig. 6-29, 6-30
    for key in ("h_front", "h_rear", "h_f", "h_r"):
        if key in h and np.any(np.isfinite(np.asarray(h[key], float))):
            axs[0].plot(s, np.asarray(h[key], float) * 1e3, lw=0.8, label=key)
    axs[0].set_ylabel("ride height [mm]")
    _, pitch = _first(h, "pitch")
    if pitch is not None:
        axs[0].twinx().plot(s, np.degrees(pitch), "k:", lw=0.8)
    for key in ("cl_a", "balance", "aero_balance"):
        if key in h:
            axs[1].plot(s, np.asarray(h[key], float), lw=0.8, label=key)
    axs[1].set(xlabel="distance [m]", ylabel="C_L A [m^2] / balance [-]")
    for a in axs:
        _legend(a, loc="lower right")
    save(fig, "ride_aero.png")
    _, ax_h = _first(h, "ax")
    _, ay_h = _first(h, "ay")
    if ax_h is not None and ay_h is not None:  # fig. 6-31
        fig, ax = plt.subplots(figsize=(5.5, 5))
        sc = ax.scatter(ay_h / 9.81, ax_h / 9.81, c=v[: len(ax_h)] * 3.6, s=3, cmap="viridis")
        if res.ggv is not None:
            g = res.ggv
            speeds = np.linspace(g["v"][0] + 10, min(g["v"][-1], v.max()), 4)
            v_first = speeds[0]
            for vv in speeds:
                i = int(np.argmin(np.abs(g["v"] - vv)))
                ay = g["frac"] * g["ay_max"][i] / 9.81
                axg = np.r_[g["ax_acc"][i], -g["ax_brk"][i][::-1]] / 9.81
                for side in (1.0, -1.0):  # the envelope at speed vv
                    ax.plot(side * np.r_[ay, ay[::-1]], axg, "k-", lw=0.5)
                if "ay_brk" in g and "brk_min" in g:  # trail_braking: the band above ay_max
                    band = g["ay_max"][i] + np.linspace(0, 1, g["brk_min"].shape[1]) * (
                        g["ay_brk"][i] - g["ay_max"][i])
                    loop_ay = np.r_[band, band[::-1]] / 9.81
                    loop_ax = -np.r_[g["brk_min"][i], g["brk_max"][i][::-1]] / 9.81
                    for side in (1.0, -1.0):
                        ax.plot(side * loop_ay, loop_ax, "k--", lw=0.5,
                                label="while braking" if (side > 0 and vv == v_first) else None)
        fig.colorbar(sc, label="speed [km/h]")
        _legend(ax, loc="lower right")
        ax.set(xlabel="a_y [g]", ylabel="a_x [g]", title="g-g-V")
        save(fig, "ggv.png")
    keys = [k for k in ("fz_fl", "fz_fr", "fz_rl", "fz_rr", "fz_f", "fz_r") if k in h]
    if keys:  # fig. 6-32, 6-33
        from scipy.signal import welch

        from inerter.solver.ocp.lap_spectrum import load_response, resample_in_time

        fig, axs = plt.subplots(2, 1, figsize=(8, 6))
        t = np.asarray(h["t"], float)
        road_of = {"fz_f": "zr_f", "fz_r": "zr_r"}
        shown_response = False
        for k in keys:
            fz = np.asarray(h[k], float)
            axs[0].plot(s[: len(fz)], fz, lw=0.7, label=k)
            n = len(fz)
            road = h.get(road_of.get(k, ""))
            if road is not None and np.ptp(np.asarray(road, float)) > 0:   # fig. 6-33: road -> load
                f, resp, _ = load_response(t[:n], np.asarray(road, float)[:n], fz)
                axs[1].semilogy(f[1:], resp[1:], lw=0.8, label=k)
                shown_response = True
            else:                                                         # smooth road: load PSD
                _, (fu,) = resample_in_time(t[:n], fz)
                f, p = welch(fu - fu.mean(), fs=200.0, nperseg=min(2048, len(fu)))
                axs[1].semilogy(f[1:], p[1:] + 1e-12, lw=0.8, label=k)
        lin = res.load_frf
        if lin is not None and shown_response:   # the lap model linearised at the lap's states
            fl = np.asarray(lin["freq_hz"], float)
            for key, style, what in (("vertical", "--", "ride modes, own road"),
                                     ("full", ":", "full car, both roads")):
                m = np.asarray(lin[key], float)
                for j, axle in enumerate(("f", "r")):
                    axs[1].semilogy(fl, m[:, j], style, lw=1.0, color=f"C{4 + 2 * j + (key == 'full')}",
                                    label=f"linearised fz_{axle}: {what}")
        axs[0].set(xlabel="distance [m]", ylabel="tyre load [N]")
        if shown_response:
            axs[1].set(xlabel="frequency [Hz]", ylabel="|load / road| [N/m]", xlim=(0, 40),
                       title="contact-patch load response to the road (H1, Welch)")
        else:
            axs[1].set(xlabel="frequency [Hz]", ylabel="load PSD [N^2/Hz]", xlim=(0, 40))
        _legend(axs[0], loc="upper right", fontsize=7)
        _legend(axs[1], loc="upper right", fontsize=7)
        save(fig, "tyre_loads.png")
    slip_keys = [
        k for k in ("alpha_fl", "alpha_rl", "kappa_rl", "alpha_f_ss", "alpha_r_ss", "kappa_r_ss") if k in h
    ]
    if slip_keys:  # fig. 6-27, 6-28
        fig, ax = plt.subplots(figsize=(8, 3.5))
        for k in slip_keys:
            ax.plot(s[: np.size(h[k])], np.asarray(h[k], float), lw=0.7, label=k)
        ax.set(xlabel="distance [m]", ylabel="slip angle [rad] / slip ratio [-]")
        _legend(ax, loc="upper right", fontsize=7)
        save(fig, "slips.png")
    return out
