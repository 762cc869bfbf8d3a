"""Contact-microphone audio for the rig: modal synthesis of impacts, scraping and pouring beads."""

from sim_rig.audio.events import AirColumn, ContactEvent, air_column_hz
from sim_rig.audio.materials import (
    MATERIALS,
    Material,
    get_material,
    material_for_shore00,
    register_material,
    shore00_to_modulus,
)
from sim_rig.audio.synth import ContactAudio, render

__all__ = [
    "MATERIALS",
    "AirColumn",
    "ContactAudio",
    "ContactEvent",
    "Material",
    "air_column_hz",
    "get_material",
    "material_for_shore00",
    "register_material",
    "render",
    "shore00_to_modulus",
]
