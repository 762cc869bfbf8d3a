"""`tactex rig ...`: the MuJoCo rig from the command line."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Annotated

import typer

from services.cli.docs import replace_section

app = typer.Typer(help="The MuJoCo rig: scenes and what its devices see.", no_args_is_help=True)


@app.command()
def view(out: Annotated[Path, typer.Option(help="folder for the PNGs")] = Path("var/rig_view"),
         scene: Annotated[str | None, typer.Option(help="a shipped scene name or a YAML/JSON file")] = None,
         seed: Annotated[int, typer.Option(help="generate a scene from this seed (when no --scene)")] = 0,
         objects: Annotated[int, typer.Option(help="objects in a generated scene")] = 4,
         target: Annotated[str | None, typer.Option(help="object to press and tap (default: the first)")] = None,
         episode: Annotated[Path | None, typer.Option(help="a MULSA dataset folder: play back an episode")] = None,
         index: Annotated[int, typer.Option(help="with --episode: the episode number")] = 0,
         ) -> None:
    """Write camera.png, depth.png, a tactile press strip and a tap's spectrogram for one scene; with
    --episode, strips of a recorded MULSA episode's streams and its spectrograms instead."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    if episode is not None:
        from services.mulsa.datasets.playback import write_episode_views

        for path in write_episode_views(episode, index, out):
            print(path)
        return
    from sim_rig.rig import scene_from_setting  # imports mujoco: after MUJOCO_GL is set
    from sim_rig.scene import generate
    from sim_rig.view import write_views

    chosen = scene_from_setting(scene) if scene else generate(seed, objects)
    for path in write_views(chosen, out, target):
        print(path)


@app.command()
def catalogue(write: Annotated[Path | None, typer.Option(help="rewrite the table between the catalogue markers")]
              = None) -> None:
    """The produce catalogue: shapes, sizes, ripeness stages and their Shore 00 bands."""
    from sim_rig.objects.catalogue import markdown_table

    if write is None:
        print(markdown_table())
    else:
        replace_section(write, "catalogue", markdown_table())


@app.command("scenes")
def list_scenes() -> None:
    """The shipped scene names."""
    from sim_rig.settings import SCENES_DIR

    for path in sorted(SCENES_DIR.glob("*.yaml")):
        print(path.stem)
