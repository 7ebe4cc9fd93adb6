"""Every ZMP formula of the seeds: the graphical construction and explicit eq. 15 of seed 001,
several measured contacts and double support (seed 002), force sensors (seed 000 eq. 27.39,
6-axis sensors, force plates) and recordings."""

from screwzmp.zmp.construction import (
    ZmpConstruction,
    ZmpConstructionBatch,
    construct_zmp,
    construct_zmp_many,
)
from screwzmp.zmp.contacts import (
    PressureCop,
    center_of_pressure,
    double_support_zmp,
    pressure_cop,
    pressure_cop_grid,
    zmp_from_contacts,
    zmp_from_contacts_many,
)
from screwzmp.zmp.explicit import explicit_zmp, explicit_zmp_many, zmp_many
from screwzmp.zmp.recording import BUNDLED, Recording, bundled_recording, load_recording
from screwzmp.zmp.sensors import (
    HUMAN_LAYOUT,
    SOLE,
    SensorLayout,
    sensor_cop,
    three_sensor_deviation,
    three_sensor_zmp,
)

__all__ = [
    "BUNDLED",
    "HUMAN_LAYOUT",
    "SOLE",
    "PressureCop",
    "Recording",
    "SensorLayout",
    "ZmpConstruction",
    "ZmpConstructionBatch",
    "bundled_recording",
    "center_of_pressure",
    "construct_zmp",
    "construct_zmp_many",
    "double_support_zmp",
    "explicit_zmp",
    "explicit_zmp_many",
    "load_recording",
    "pressure_cop",
    "pressure_cop_grid",
    "sensor_cop",
    "three_sensor_deviation",
    "three_sensor_zmp",
    "zmp_from_contacts",
    "zmp_from_contacts_many",
    "zmp_many",
]
