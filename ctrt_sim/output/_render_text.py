"""The words on the animation's frames: pure functions of the run and the frame.

Names are the paper's (``r_c``, ``r_h``, ``R_h``, ``T_ext``, ``mu_c``); lengths
in coin radii ``R_c`` and tensions in ``T0 = 4 G h0``, with millimetres and N/m
beside them when the scene has ``[units]``.
"""

from __future__ import annotations

from ..sim.kinds import EventKind, Phase, StopReason

# the colour of each frame kind (the animation's own: a cascade is a slip at one instant)
PHASE_COLOR = {
    "stick": Phase.STICK.color,
    "cascade": Phase.SLIP.color,
    "slip": Phase.SLIP.color,
    "creep": Phase.CREEP.color,
    "fall": "tab:red",
    "end": "0.2",
}
END_BANNER = {  # the last frame of a run whose push ran to its end
    StopReason.END_OF_PUSH: "END OF PUSH: the pocket still holds the coin",
    StopReason.CREEPING: "END OF PUSH: still creeping, the coin is held",
    StopReason.SLIPPING: "END OF PUSH: still slipping, the coin is held",
}
MAX_NAME = 60
NOTE_WIDTH = 150  # characters per line of the caption's notes


def title_lines(sc) -> tuple[str, str]:
    """The scene's name and its parameters (material, r_c, friction, slip model)."""
    name = sc.name if len(sc.name) <= MAX_NAME else sc.name[: MAX_NAME - 1] + "…"
    slip = f"rate-dependent slip, drag {sc.drag:g} T0 s" if sc.drag else "quasi-static slip"
    return name, (
        f"{sc.material!r} sheet, r_c = {sc.r_c:g} (stretch {1 / sc.r_c:.3g} on the coin), "
        f"μ_s = {sc.mu_s:g}, μ_k = {sc.mu_k:g}, {slip}"
    )


def slip_label(res) -> str:
    """What the sliding rows of this run are, for the legends (short)."""
    return "rate slip" if res.scene.drag else "cascade"


def banner(frame, res, after_restick: bool, back: bool, now: str = "") -> tuple[str, str]:
    """The phase written on the frame, and its colour (``now``: an event at this frame)."""
    k = frame.kind
    if now == EventKind.RESTICK and k != "end":
        return "RE-STICK: kinetic friction holds the rubber again", PHASE_COLOR["stick"]
    if k == "stick":
        txt = "STICK again: the pocket holds the coin" if after_restick else None
        txt = txt or "STICK: the pocket holds the coin"
    elif k in ("cascade", "slip"):
        txt = (
            "BACK-SLIP: the rubber slides back under the coin"
            if back
            else "SLIP: the rubber slides round the coin's edge"
        )
    elif k == "creep":
        txt = "CREEP: the rubber creeps round the edge as the push rises"
    elif k == "fall":
        txt = "EJECTED: the pocket lets go, the coin falls"
    elif res.ejected and frame.fall is None:
        txt = "THROUGH THE RUBBER: let go below the cup's bottom"
    elif res.ejected:
        txt = "THROUGH THE RUBBER: the coin lies in the cup"
    else:
        stop = StopReason(res.stop_reason)
        txt = (
            END_BANNER[stop]
            if stop.push_ended
            else f"RUN STOPPED ({stop.label}): the last state solved"
        )
    return txt, PHASE_COLOR[k]


def clock(frame, t: float, t_ej: float | None, world=None, units=None, drop=None) -> str:
    """How the frame's time relates to the simulated time.

    ``drop`` is the coin's fall after the ejection (coin radii, 0: none); the fall
    time on the frames is its free fall, ``sqrt(2 drop / g)``.
    """
    k, s = frame.kind, frame.slow
    if k == "stick":
        pace = "real time" if s == 1 else f"played {1 / s:g}x faster"
        return f"t = {t:.3f} s   ({pace})"
    if k == "cascade":
        n, m = frame.sub
        return f"cascade at t = {t:.4f} s (one instant), slowed down: sub-state {n} of {m}"
    if k in ("slip", "creep"):
        pace = "real time" if s == 1 else f"slowed down {s:g}x"
        return f"t = {t:.4f} s   ({pace}: {'rate-dependent slip' if k == 'slip' else 'creep'})"
    if k == "fall":
        if frame.fall_t is None:
            return f"fall after t = {t_ej:.4f} s: an illustration (no [units]: no time scale)"
        return f"t = {t_ej:.4f} s + {1000 * frame.fall_t:.0f} ms of free fall (slowed down {s:g}x)"
    if frame.row is None and frame.fall is None:
        return f"t = {t_ej:.4f} s: let go below the cup's bottom, no fall (see the note)"
    if frame.row is None and drop is not None:
        return _landed(frame, drop, world, units)
    return f"t = {t:.3f} s: the end"


def _landed(frame, drop: float, world, units) -> str:
    if units is None or frame.fall_t is None:
        return f"the coin fell {drop:.2f} R_c to the cup's bottom (no [units]: no time scale)"
    out = (
        f"the coin fell {drop * units.coin_radius_mm:.1f} mm to the cup's bottom: "
        f"{1000 * frame.fall_t:.0f} ms of free fall"
    )
    return out + (" (cup depth assumed)" if world is not None and not world.depth_given else "")


def friction_number(mu: float) -> str:
    """``mu_c`` in seven characters, never a rounded zero: ``  0.651`` or ``1.2e-05``."""
    return f"{mu:7.3f}" if abs(mu) >= 0.01 or mu == 0 else f"{mu:7.1e}"


def state_lines(row, e, zc: float, units) -> str:
    """The numbers of a drawn state: tension, the material on the edge, the hole, friction."""
    T = row["T_ext_T0"]
    lines = [f"T_ext {T:7.4f} T0" + (f" ({T * units.T0_N_per_m:.3g} N/m)" if units else "")]
    if e is None:
        lines += [
            f"r_c   {row['r_c']:7.4f} at ejection",
            "fold gone: the sheet",
            "relaxes flat at the rim",
        ]
        return "\n".join(lines)
    depth = max(-zc + 0.0, 0.0)
    lines += [
        f"r_c   {e.r_c:7.4f} (stretch {1 / e.r_c:.3g})",
        f"r_h   {e.r_h:7.4f}",
        f"R_h   {e.R_h:7.4f} (coin edge: 1)",
        f"μ_c   {friction_number(e.mu_c)}",
        f"coin  {depth:5.2f} R_c"
        + (f" ({depth * units.coin_radius_mm:.1f} mm)" if units else "")
        + " down",
    ]
    return "\n".join(lines)


def scale_notes(world, units, drop: float | None, z_ej: float = 0.0) -> list[str]:
    """What the frame cannot draw as the scene gives it, one short sentence each.

    Parameters
    ----------
    world : World
        The frame (coin radii).
    units : Units or None
        ``[units]``.
    drop : float or None
        The coin's fall after the ejection (coin radii); None without an ejection.
    z_ej : float
        The coin's centre at the ejection (coin radii).

    Returns
    -------
    list of str
        Empty when the coin's thickness and the cup's depth are the scene's and
        the pocket stays inside the cup.
    """
    mm = units.coin_radius_mm if units is not None else None
    out = []
    if not world.tc_given:
        why = "no coin_thickness_mm" if units else "no [units]"
        size = f"{world.tc:.2g} R_c" + (f" = {world.tc * mm:.2g} mm" if mm else "")
        out.append(f"not to scale: the coin's thickness ({why}: drawn {size})")
    if not world.depth_given:
        why = "no cup_depth_mm" if units else "no [units]"
        size = f"{world.depth:.2g} R_c" + (f" = {world.depth * mm:.0f} mm" if mm else "")
        fall = "; the fall time assumes it" if mm and drop else ""
        out.append(f"not to scale: the cup's depth ({why}: drawn {size}{fall})")
    elif world.below_cup:
        note = (
            f"cup {units.cup_depth_mm:g} mm as given; the pocket reaches "
            f"{-world.z_low * mm:.0f} mm: drawn below the cup's bottom"
        )
        if drop == 0.0:
            below = (-world.depth - (z_ej - world.tc / 2)) * mm
            note += f"; the coin is let go {below:.0f} mm below it: no fall"
        out.append(note)
    return out


def caption(world, units, r_c0: float, notes=()) -> str:
    """What is drawn to scale, the drawing choices (two lines) and the run's notes
    (what is not drawn as the scene gives it, wrapped, at most two lines)."""
    import textwrap

    scale = ["coin radius" + (" and thickness" if world.tc_given else "")]
    if world.depth_given:
        scale.append(f"cup depth ({units.cup_depth_mm:g} mm)")
    lines = [
        f"To scale, in coin radii R_c: {', '.join(scale)}, R(r) on and under the coin, "
        "the hole R_h, region 3's developed length.",
        f"Dots: fixed material radii r (red: r = {r_c0:g}, on the coin's edge at t = 0). "
        "Drawing choices: region 3 as a cone to a fixed rim, layers apart, arrow ~ T_ext.",
    ]
    if notes:
        lines += textwrap.wrap("Note: " + "; ".join(notes) + ".", NOTE_WIDTH)
    return "\n".join(lines)
