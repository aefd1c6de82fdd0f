"""The units of a checkpoint's columns and attributes (docs/CHECKPOINT.md), in one place.

SI throughout; the disks have unit thickness, so masses, forces and energies are per metre of
thickness. "-" marks an identifier, a counter or a name, "1" a dimensionless number. A name
this table does not know (a producer's diagnostic) has the unit None.

``unit_of`` is the one lookup: when checkpoints carry a ``units`` attribute per dataset, it is
given as ``stored`` and wins over the table.
"""

_GRAIN = {"id": "-", "x": "m", "y": "m", "radius": "m"}
_WALL_CONTACT = {"normal_force": "N/m", "tangential_force": "N/m", "overlap": "m"}

CHECKPOINT_UNITS = {
    # Root attributes.
    "": {"format": "-", "format_version": "-", "state_digest": "-", "producer": "-", "run_id": "-",
         "cycle": "-", "step": "-", "time": "s", "config": "-"},
    "state/grains": {
        **_GRAIN, "vx": "m/s", "vy": "m/s", "omega": "rad/s", "mass": "kg/m", "inertia": "kg m",
        "fx": "N/m", "fy": "N/m", "torque": "N",
        **{f"{name}_{wall}": unit for wall in ("bottom", "top") for name, unit in (
            ("wall_spring", "m"), ("wall_normal_force", "N/m"), ("wall_tangential_force", "N/m"),
            ("wall_overlap", "m"))},
    },
    "state/contacts": {"i": "-", "j": "-", "spring": "m", "normal_force": "N/m", "tangential_force": "N/m",
                       "overlap": "m", "normal_x": "1", "normal_y": "1"},
    "state/walls": {"width": "m", "y_bottom": "m", "y_top": "m", "v_bottom": "m/s", "v_top": "m/s",
                    "force_bottom_x": "N/m", "force_bottom_y": "N/m", "force_top_x": "N/m", "force_top_y": "N/m"},
    "state/protocol": {"phase": "-", "cycle": "-", "step": "-", "time": "s", "height0": "m", "dt": "s",
                       "strain_rate": "1/s", "friction": "1", "rng_state": "-", "approach_done": "-",
                       "approach_step": "-", "compaction_speed": "m/s", "interval": "-", "interval_start": "-",
                       "interval_steps": "-", "previous_loop_sigma_yy": "Pa"},
    "samples": {"step": "-", "time": "s", "eps_yy": "1", "sigma_xx": "Pa", "sigma_yy": "Pa", "sigma_xy": "Pa",
                "wall_force_bottom": "N/m", "wall_force_top": "N/m", "porosity": "1", "coordination": "1",
                "kinetic_energy": "J/m", "phase": "-", "strain_rate": "1/s"},
    "peak": {"cycle": "-", "step": "-", "time": "s", "eps_yy": "1", "sigma_xx": "Pa", "sigma_yy": "Pa",
             "sigma_xy": "Pa", "mean_radius": "m", "width": "m", "y_bottom": "m", "y_top": "m"},
    "peak/grains": dict(_GRAIN),
    "peak/contacts": {"i": "-", "j": "-", **_WALL_CONTACT, "branch_x": "m", "branch_y": "m",
                      "normal_x": "1", "normal_y": "1"},
    "peak/wall_contacts": {"grain": "-", "wall": "-", **_WALL_CONTACT},
}


def unit_of(group, name, stored=None):
    """The unit of column or attribute ``name`` of checkpoint group ``group`` ("state/grains";
    "" for the root): the file's own (``stored``) when it has one, else the table's, else None."""
    if stored is not None:
        return stored
    return CHECKPOINT_UNITS.get(group, {}).get(name)
