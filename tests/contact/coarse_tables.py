"""Coarse computed-table settings shared by the loaded-contact tests (seconds, not minutes)."""

from contact.fe_tooth import ToothMeshSettings
from contact.tables_builder import TableSettings


def coarse_settings(angles: int = 8) -> TableSettings:
    """Table settings with a coarse FE tooth mesh (6 x 2 x 8) and 5 x 7 compliance stations.

    Used by the tests of invariants, limits and trends of the loaded contact
    that hold at this resolution; the default settings are the converged ones
    (docs/fe_convergence.md).
    """
    return TableSettings(
        angles=angles,
        fe_mesh=ToothMeshSettings(n_profile=6, n_thickness=2, n_length=8),
        profile_stations=5,
        length_stations=7,
    )
