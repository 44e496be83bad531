"""Build hooks that ship ``pomdpc_gym_hook.pth`` to site-packages (metadata: pyproject.toml).

Gymnasium 1.x no longer loads ``gymnasium.envs`` entry points, so the plain id
``pomdpc/Model-v0`` is registered by a start-up hook (see ``pomdpc_gym_hook.py``) that a
``.pth`` file in site-packages runs. A file reaches site-packages only from the root of a
wheel, and setuptools puts no ``.pth`` there on its own:

* regular wheels (``pip install .``, ``pip wheel .``): ``build_py`` copies the ``.pth`` into
  ``build_lib``, whose contents are the wheel's root (and lists it as a source file, so
  sdists carry it);
* PEP 660 editable wheels (``pip install -e .``): in editable mode ``build_py`` builds
  nothing and the wheel holds only setuptools' own finder and ``.pth``, so
  ``editable_wheel`` adds ours to the finished wheel, with its RECORD line.
"""

import base64
import hashlib
import zipfile
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.command.editable_wheel import editable_wheel

HOOK_PTH = "pomdpc_gym_hook.pth"


class BuildPyWithHook(build_py):
    """``build_py`` that also puts the hook ``.pth`` at the root of the build."""

    def run(self) -> None:
        super().run()
        if not self.editable_mode:
            self.copy_file(HOOK_PTH, str(Path(self.build_lib, HOOK_PTH)), preserve_mode=False)

    def get_outputs(self, include_bytecode: bool = True) -> list[str]:
        outputs = super().get_outputs(include_bytecode)
        if self.editable_mode:  # nothing is copied then (editable_wheel adds the file)
            return outputs
        return [*outputs, str(Path(self.build_lib, HOOK_PTH))]

    def get_source_files(self) -> list[str]:
        return [*super().get_source_files(), HOOK_PTH]


class EditableWheelWithHook(editable_wheel):
    """``editable_wheel`` whose wheel also installs the hook ``.pth``."""

    def run(self) -> None:
        super().run()
        wheels = sorted(Path(self.dist_dir).glob("*-0.editable-*.whl"))
        if len(wheels) != 1:
            raise RuntimeError(f"expected one editable wheel in {self.dist_dir}, found {wheels}")
        add_to_wheel(wheels[0], HOOK_PTH, Path(HOOK_PTH).read_bytes())


def add_to_wheel(wheel: Path, name: str, content: bytes) -> None:
    """Rewrite ``wheel`` with the file ``name`` at its root and a RECORD line for it.

    A zip member cannot be replaced in place, and the RECORD must list every file with its
    sha256 (urlsafe base64, unpadded) and size, so the archive is copied.
    """
    digest = base64.urlsafe_b64encode(hashlib.sha256(content).digest()).rstrip(b"=")
    record_line = f"{name},sha256={digest.decode()},{len(content)}\n".encode()
    rewritten = wheel.with_name(wheel.name + ".tmp")
    with zipfile.ZipFile(wheel) as old:
        if name in old.namelist():
            return
        with zipfile.ZipFile(rewritten, "w", zipfile.ZIP_DEFLATED) as new:
            new.writestr(name, content)
            for info in old.infolist():
                data = old.read(info)
                if info.filename.endswith(".dist-info/RECORD"):
                    data = data.rstrip(b"\n") + b"\n" + record_line
                new.writestr(info, data)
    rewritten.replace(wheel)


setup(cmdclass={"build_py": BuildPyWithHook, "editable_wheel": EditableWheelWithHook})
