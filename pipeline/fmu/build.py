"""Build the arm_servo FMU of one arm from ``fmus/arm_servo`` with gcc.

Steps: generate the FK C code with CasADi (:mod:`pipeline.fmu.codegen`), render the
model description from its template with the arm's start values, compile one shared
library, and zip everything (deterministically: same sources and arm -> same bytes).
"""
from __future__ import annotations

import hashlib
import logging
import shutil
import subprocess
import tempfile
import uuid
import zipfile
from pathlib import Path

import fmpy
import jinja2

from casadi_models.arm import Arm, load_arm
from pipeline.fmu.codegen import FK_NAME, generate_fk_c
from pipeline.fmu.model import UNITS, ServoSettings, fmu_parameters, variables

log = logging.getLogger("pipeline.fmu.build")

ROOT = Path(__file__).resolve().parents[2]
MODEL = "arm_servo"
SOURCE_DIR = ROOT / "fmus" / MODEL
HAND_WRITTEN = ("model.h", "model.c", "fmi2Functions.c")
FMI_HEADERS = Path(fmpy.__file__).parent / "c-code"
CFLAGS = ("-std=c99", "-O2", "-fPIC", "-shared", "-Wall")
ZIP_DATE = (1980, 1, 1, 0, 0, 0)  # fixed timestamps make the archive reproducible


class BuildError(RuntimeError):
    """gcc failed; the message carries its output."""


def _guid(*parts: bytes) -> str:
    h = hashlib.sha256(b"".join(hashlib.sha256(p).digest() for p in parts)).digest()
    return "{" + str(uuid.UUID(bytes=h[:16], version=5)) + "}"


def render_model_description(arm: Arm, servo: ServoSettings, guid: str, sources: list[str],
                             step_size: float, stop_time: float, source_dir: Path = SOURCE_DIR) -> str:
    """The modelDescription.xml of ``arm`` from the template in ``source_dir``."""
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(source_dir)), autoescape=True,
                             undefined=jinja2.StrictUndefined, keep_trailing_newline=True)
    params = fmu_parameters(arm, servo)
    var = variables(arm, params)
    outputs = [k + 1 for k, v in enumerate(var) if v["causality"] == "output"]
    units = [{"name": k, "base": v} for k, v in UNITS.items()]
    return env.get_template("modelDescription.xml.j2").render(
        guid=guid, arm=arm, variables=var, outputs=outputs, units=units, sources=sources,
        step_size=repr(float(step_size)), stop_time=repr(float(stop_time)))


def _compile(src: Path, out_so: Path, guid: str) -> None:
    c_files = [str(src / f) for f in sorted(p.name for p in src.glob("*.c"))]
    cmd = ["gcc", *CFLAGS, f'-DINSTANTIATION_TOKEN="{guid}"', f"-I{FMI_HEADERS}", f"-I{src}",
           "-o", str(out_so), *c_files, "-lm"]
    log.info("compiling: %s", " ".join(cmd))
    res = subprocess.run(cmd, capture_output=True, text=True)
    # The generated FK has unused-parameter warnings; show ours only.
    ours = [ln for ln in res.stderr.splitlines() if FK_NAME not in ln]
    if res.returncode != 0:
        raise BuildError(f"gcc failed ({res.returncode}):\n{res.stderr}")
    if any("warning" in ln for ln in ours):
        log.warning("gcc warnings:\n%s", "\n".join(ours))


def _zip(files: dict[str, Path], out: Path) -> None:
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".fmu.part")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zf:
        for arcname in sorted(files):
            info = zipfile.ZipInfo(arcname, date_time=ZIP_DATE)
            info.external_attr = 0o644 << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            zf.writestr(info, files[arcname].read_bytes())
    tmp.replace(out)


def build_fmu(arm: Arm | str, out: str | Path, servo: ServoSettings, *, step_size: float = 0.01,
              stop_time: float = 1.0, source_dir: str | Path = SOURCE_DIR,
              fk_dir: str | Path | None = None) -> Path:
    """Build ``out`` (an .fmu) for ``arm`` from the sources in ``source_dir``.

    ``fk_dir`` holds ``arm_servo_fk.c/.h`` (generated here when None). The FMU carries
    its sources in ``sources/``; its GUID is a hash of the sources and the model
    description, so any change in either gives a new GUID and a different archive.
    """
    arm = load_arm(arm) if isinstance(arm, str) else arm
    source_dir, out = Path(source_dir), Path(out)
    with tempfile.TemporaryDirectory(prefix="arm_servo_build_") as tmp:
        src = Path(tmp) / "sources"
        src.mkdir()
        for f in HAND_WRITTEN:
            shutil.copy(source_dir / f, src / f)
        if fk_dir is None:
            generate_fk_c(src)
        else:
            for f in (f"{FK_NAME}.c", f"{FK_NAME}.h"):
                shutil.copy(Path(fk_dir) / f, src / f)
        names = sorted(p.name for p in src.iterdir())
        blobs = [(src / n).read_bytes() for n in names]
        draft = render_model_description(arm, servo, "{}", names, step_size, stop_time, source_dir)
        guid = _guid(*blobs, draft.encode())
        md = Path(tmp) / "modelDescription.xml"
        md.write_text(render_model_description(arm, servo, guid, names, step_size, stop_time, source_dir))
        so = Path(tmp) / "binaries" / "linux64" / f"{MODEL}.so"
        so.parent.mkdir(parents=True)
        _compile(src, so, guid)
        files = {"modelDescription.xml": md, f"binaries/linux64/{MODEL}.so": so}
        files.update({f"sources/{n}": src / n for n in names})
        _zip(files, out)
    log.info("built %s (arm %s, GUID %s)", out, arm.name, guid)
    return out


def fmu_sha256(path: str | Path) -> str:
    """SHA-256 of an FMU file (hex)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()



