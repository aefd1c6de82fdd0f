"""The units of a checkpoint's columns and attributes (docs/CHECKPOINT.md).

The table is the checkpoint schema's (checkpoints/schema.cpp, through ``_core``), the one the
simulator labels its files from, so it cannot drift from what the files say. Units are
UDUNITS-2 strings, SI throughout; the disks have unit thickness, so masses, forces and energies
are per metre of thickness. "1" is dimensionless (counts, indices and flags included), "-" marks
a string. A name the schema does not list (another producer's diagnostic) has the unit None.

``unit_of`` is the one lookup: a unit the file stores (a dataset's ``units``, an attribute's
``NAME_units``) is given as ``stored`` and wins; a version-1 file stores none and means the
schema's.
"""
from . import _core

# {group: {name: unit}}; "" is the root; groups and names in the order of docs/CHECKPOINT.md.
CHECKPOINT_UNITS = _core.checkpoint_units()


def unit_of(group, name, stored=None):
    """The unit of column or attribute ``name`` of checkpoint group ``group`` ("state/grains";
    "" for the root): the file's own (``stored``) when it has one, else the schema's, else None."""
    if stored is not None:
        return stored
    return CHECKPOINT_UNITS.get(group, {}).get(name)
