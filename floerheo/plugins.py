"""Where the floerheo LAMMPS plugins live, for the wheel's `lmp` entry point."""

from pathlib import Path

PLUGIN_DIR = Path(__file__).resolve().parent / "lammps_plugins"


def plugin_dir() -> str:
    """Folder with ``*plugin.so`` files; `lmp` adds it to LAMMPS_PLUGIN_PATH."""
    return str(PLUGIN_DIR)


def drag_plugin_built() -> bool:
    return (PLUGIN_DIR / "floerheoplugin.so").is_file()
