"""Build FMUs from ``fmus/``: the shared FMI glue (``fmus/common``) and one model folder.

:func:`package_fmu` is model-independent: it takes a model folder, the variable table
and the FMI version (2.0 or 3.0 Co-Simulation), generates ``fmu_config.h`` (model
identifier, instantiation token) and ``start_values.h`` (every start value, from the
same table as ``modelDescription.xml``), renders the model description and
``documentation/index.html``, compiles one shared library named after the model
identifier and zips everything (deterministically: same inputs -> same bytes).
:func:`build_fmu` is the arm_servo FMU of one arm.
"""
from __future__ import annotations

import datetime
import hashlib
import logging
import math
import os
import re
import shutil
import subprocess
import tempfile
import uuid
import zipfile
from pathlib import Path
from typing import Any

import fmpy
import jinja2

from casadi_models.arm import Arm
from casadi_models.arm_files import load_arm
from pipeline.fmu.servo.codegen import FK_NAME, generate_fk_c
from pipeline.fmu.servo.model import TIME_VR, UNITS, ServoSettings, fmu_parameters, variables

log = logging.getLogger("pipeline.fmu.build")

ROOT = Path(__file__).resolve().parents[2]
COMMON_DIR = ROOT / "fmus" / "common"
MODEL = "arm_servo"
SOURCE_DIR = ROOT / "fmus" / MODEL
MODEL_SOURCES = ("model.h", "model.c")          # what a model folder ships besides generated code
COMMON_SOURCES = ("model_api.h", "fmu_support.c")
GLUE = {2: "fmi2Functions.c", 3: "fmi3Functions.c"}
FMI_HEADERS = {2: ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h"),
               3: ("fmi3Functions.h", "fmi3FunctionTypes.h", "fmi3PlatformTypes.h")}
FMI_HEADER_DIR = Path(fmpy.__file__).parent / "c-code"
PLATFORM = {2: fmpy.platform, 3: fmpy.platform_tuple}  # binaries/<this>/ (linux64, x86_64-linux)
# -fvisibility=hidden: only the FMI functions (declared with visibility "default" by the FMI
# headers) are exported, so the model and glue symbols that every FMU of fmus/ shares
# (model_do_step, ...) cannot bind across two FMUs loaded into one process.
CFLAGS = ("-std=c99", "-O2", "-fPIC", "-shared", "-Wall", "-fvisibility=hidden")
ZIP_DATE = (1980, 1, 1, 0, 0, 0)  # fixed timestamps make the archive reproducible
C_TYPE = {"Real": "VAR_REAL", "Integer": "VAR_INT", "Boolean": "VAR_BOOL", "Enumeration": "VAR_ENUM"}
# Who made the FMUs, stated in every modelDescription.xml.
AUTHOR = "agri-arm-design project (open pipeline for designing agricultural robot arms)"
# The project's licence (LICENSE, pyproject.toml): the FMU's sources are the project's own.
LICENSE = "BSD-3-Clause (see LICENSE of the agri-arm-design project)"
GENERATION_TOOL = "agri-arm-design pipeline/fmu/build.py"


def project_version() -> str:
    """The installed agri-arm-design version (pyproject), the FMU's ``version`` attribute."""
    from importlib.metadata import PackageNotFoundError, version
    try:
        return version("agri-arm-design")
    except PackageNotFoundError:  # a source tree without installation
        m = re.search(r'^version = "([^"]+)"', (ROOT / "pyproject.toml").read_text(), re.M)
        return m.group(1) if m else "unknown"


def generation_date() -> str:
    """``generationDateAndTime`` (UTC, xs:dateTime), reproducible: ``SOURCE_DATE_EPOCH`` when set,
    else the date of the last commit touching fmus/ or pipeline/fmu/, else 1980-01-01 (the zip date)."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch is None:
        try:
            res = subprocess.run(["git", "-C", str(ROOT), "log", "-1", "--format=%ct", "--", "fmus", "pipeline/fmu"],
                                 capture_output=True, text=True, timeout=10)
            epoch = res.stdout.strip() or None
        except (OSError, subprocess.SubprocessError):
            epoch = None
    if epoch is None:
        return datetime.datetime(*ZIP_DATE, tzinfo=datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    return datetime.datetime.fromtimestamp(int(epoch), datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


class BuildError(RuntimeError):
    """gcc failed; the message carries its output."""


def model_identifier(arm_name: str, model: str = MODEL) -> str:
    """The FMU's modelName and modelIdentifier for an arm, e.g. ``arm_servo_apple6`` (a C identifier)."""
    return f"{model}_{re.sub(r'[^A-Za-z0-9_]', '_', arm_name)}"


def _guid(*parts: bytes) -> str:
    h = hashlib.sha256(b"".join(hashlib.sha256(p).digest() for p in parts)).digest()
    return "{" + str(uuid.UUID(bytes=h[:16], version=5)) + "}"


def _env(model_dir: Path) -> jinja2.Environment:
    return jinja2.Environment(loader=jinja2.FileSystemLoader([str(model_dir), str(COMMON_DIR)]), autoescape=True,
                              undefined=jinja2.StrictUndefined, keep_trailing_newline=True)


def model_structure(var: list[dict[str, Any]], fmi_version: int) -> tuple[list[dict], list[dict]]:
    """Outputs and initial unknowns with their direct input dependencies (FMI 2: 1-based indices, FMI 3: value references)."""
    index = {v["name"]: (k + 1 if fmi_version == 2 else v["vr"]) for k, v in enumerate(var)}
    outputs = [{"index": index[v["name"]], "dependencies": [index[d] for d in v.get("depends", [])]}
               for v in var if v["causality"] == "output"]
    return outputs, [dict(u) for u in outputs]


def render_model_description(fmi_version: int, identifier: str, guid: str, description: str,
                             var: list[dict[str, Any]], c_sources: list[str], step_size: float, stop_time: float,
                             model_dir: Path = SOURCE_DIR, time_vr: int = TIME_VR,
                             units: dict[str, dict[str, int]] = UNITS,
                             type_definitions: list[dict[str, Any]] | None = None,
                             date: str | None = None) -> str:
    """The modelDescription.xml of one FMU from the shared template of ``fmi_version``.

    ``units``: unit name -> SI base-unit exponents; ``time_vr``: value reference of the
    independent variable (listed by FMI 3.0 only); ``type_definitions``: Enumeration types
    (name, description, items of name, value, description); ``date``: generationDateAndTime
    (default :func:`generation_date`).
    """
    outputs, initial = model_structure(var, fmi_version)
    units = [{"name": k, "base": v} for k, v in units.items()]
    return _env(model_dir).get_template(f"fmi{fmi_version}ModelDescription.xml.j2").render(
        identifier=identifier, guid=guid, description=description, variables=var, outputs=outputs,
        initial_unknowns=initial, units=units, c_sources=c_sources, time_vr=time_vr,
        step_size=repr(float(step_size)), stop_time=repr(float(stop_time)),
        type_definitions=type_definitions or [], author=AUTHOR, version=project_version(), license=LICENSE,
        generation_tool=GENERATION_TOOL, date=date or generation_date())


def config_header(identifier: str, guid: str) -> str:
    """``fmu_config.h``: what identifies this FMU to the shared glue."""
    return (f"/* Generated by pipeline/fmu/build.py for {identifier}: do not edit. */\n"
            "#ifndef FMU_CONFIG_H\n#define FMU_CONFIG_H\n"
            f"#define MODEL_IDENTIFIER {identifier}\n"
            f'#define MODEL_IDENTIFIER_STR "{identifier}"\n'
            f'#define INSTANTIATION_TOKEN "{guid}"\n'
            "#endif\n")


def start_values_header(identifier: str, var: list[dict[str, Any]]) -> str:
    """``start_values.h``: every start value of the model description as C data (included by fmu_support.c)."""
    rows = []
    for v in var:
        if v["start"] is None:
            continue
        s = v["start"]
        if v["type"] == "Real":
            rows.append(f"    {{{v['vr']}, VAR_REAL, 0, {float(s)!r}}},  /* {v['name']} */")
        elif v["type"] in ("Integer", "Enumeration"):
            rows.append(f"    {{{v['vr']}, {C_TYPE[v['type']]}, {int(s)}, 0.0}},  /* {v['name']} */")
        else:
            rows.append(f"    {{{v['vr']}, VAR_BOOL, {int(s == 'true')}, 0.0}},  /* {v['name']} */")
    bounds = []
    for v in var:
        if v["type"] != "Real" or v["causality"] != "parameter" or (v.get("min") is None and v.get("max") is None):
            continue
        lo = "-INFINITY" if v.get("min") is None else repr(float(v["min"]))
        hi = "INFINITY" if v.get("max") is None else repr(float(v["max"]))
        bounds.append(f'    {{{v["vr"]}, "{v["name"]}", {lo}, {hi}}},')
    if not bounds:  # C has no empty arrays: a bound nothing violates
        bounds.append('    {0u, "", -INFINITY, INFINITY},')
    return (f"/* Generated by pipeline/fmu/build.py for {identifier} from the same values as its\n"
            " * modelDescription.xml: the start value of every variable, applied at instantiation\n"
            " * and by reset, and the min/max of every bounded Real parameter, checked when\n"
            " * initialisation ends. Do not edit. */\n"
            "static const StartValue START_VALUES[] = {\n" + "\n".join(rows) + "\n};\n\n"
            "static const Bound BOUNDS[] = {\n" + "\n".join(bounds) + "\n};\n")


def build_description(identifier: str, c_sources: list[str]) -> str:
    """``sources/buildDescription.xml`` of an FMI 3.0 source FMU."""
    files = "\n".join(f'      <SourceFile name="{f}"/>' for f in c_sources)
    return ('<?xml version="1.0" encoding="UTF-8"?>\n<fmiBuildDescription fmiVersion="3.0">\n'
            f'  <BuildConfiguration modelIdentifier="{identifier}">\n    <SourceFileSet language="C99">\n'
            f"{files}\n    </SourceFileSet>\n  </BuildConfiguration>\n</fmiBuildDescription>\n")


def _compile(src: Path, out_so: Path) -> None:
    c_files = [str(src / f) for f in sorted(p.name for p in src.glob("*.c"))]
    cmd = ["gcc", *CFLAGS, "-o", str(out_so), *c_files, "-lm"]  # the sources compile as shipped: no -D, no -I
    log.info("compiling: %s", " ".join(cmd))
    res = subprocess.run(cmd, capture_output=True, text=True)
    # CasADi's generated code has unused-parameter warnings; show ours only.
    generated = [p.stem for p in src.glob("*.c") if "generated by CasADi" in p.read_text()[:200]]
    ours = [ln for ln in res.stderr.splitlines() if not any(g in ln for g in [FK_NAME, *generated])]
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


def package_fmu(out: str | Path, *, fmi_version: int, identifier: str, description: str,
                var: list[dict[str, Any]], model_files: dict[str, Path], step_size: float, stop_time: float,
                model_dir: Path, doc_context: dict[str, Any] | None = None,
                units: dict[str, dict[str, int]] = UNITS, time_vr: int = TIME_VR,
                type_definitions: list[dict[str, Any]] | None = None) -> str:
    """Build the Co-Simulation FMU ``out`` of one model; returns its GUID (instantiation token).

    ``model_files`` are the model's sources by file name (model.h, model.c, generated code);
    ``var`` the variable table (dicts with name, vr, causality, variability, type, unit,
    start, initial, description, depends: the input names an output depends on directly).
    The defaults of ``units`` and ``time_vr`` are arm_servo's. The documentation template
    ``documentation.html.j2`` is looked up in ``model_dir``, then ``fmus/common``.
    """
    if fmi_version not in GLUE:
        raise ValueError(f"fmi_version {fmi_version}; allowed 2 or 3")
    out = Path(out)
    with tempfile.TemporaryDirectory(prefix=f"{identifier}_build_") as tmp:
        src = Path(tmp) / "sources"
        src.mkdir()
        for name, path in model_files.items():
            shutil.copy(path, src / name)
        for name in (*COMMON_SOURCES, GLUE[fmi_version]):
            shutil.copy(COMMON_DIR / name, src / name)
        for name in FMI_HEADERS[fmi_version]:
            shutil.copy(FMI_HEADER_DIR / name, src / name)
        c_sources = sorted(p.name for p in src.glob("*.c"))
        blobs = [(src / n).read_bytes() for n in sorted(p.name for p in src.iterdir())]
        args = (fmi_version, identifier, "{}", description, var, c_sources, step_size, stop_time, model_dir,
                time_vr, units, type_definitions, generation_date())
        guid = _guid(*blobs, render_model_description(*args).encode())
        (src / "fmu_config.h").write_text(config_header(identifier, guid))
        (src / "start_values.h").write_text(start_values_header(identifier, var))
        if fmi_version == 3:
            (src / "buildDescription.xml").write_text(build_description(identifier, c_sources))
        md = Path(tmp) / "modelDescription.xml"
        md.write_text(render_model_description(fmi_version, identifier, guid, *args[3:]))
        doc = Path(tmp) / "index.html"
        doc.write_text(_env(model_dir).get_template("documentation.html.j2").render(
            identifier=identifier, description=description, fmi_version=fmi_version, guid=guid,
            variables=var, step_size=step_size, **(doc_context or {})))
        so = Path(tmp) / "binaries" / PLATFORM[fmi_version] / f"{identifier}{fmpy.sharedLibraryExtension}"
        so.parent.mkdir(parents=True)
        _compile(src, so)
        files = {"modelDescription.xml": md, "documentation/index.html": doc,
                 f"binaries/{PLATFORM[fmi_version]}/{so.name}": so}
        files.update({f"sources/{p.name}": p for p in src.iterdir()})
        _zip(files, out)
    log.info("built %s (FMI %d.0, %s, token %s)", out, fmi_version, identifier, guid)
    return guid


def arm_description(arm: Arm) -> str:
    """The model description's one-line description of an arm's FMU."""
    kinds = "".join(j.type for j in arm.joints)
    return (f"Joint-level servo model of the {arm.name} arm ({arm.n} joints {kinds}, {arm.convention} DH); "
            "tool pose from CasADi-generated FK")


def build_fmu(arm: Arm | str, out: str | Path, servo: ServoSettings, *, step_size: float = 0.01,
              stop_time: float = 1.0, source_dir: str | Path = SOURCE_DIR,
              fk_dir: str | Path | None = None, fmi_version: int = 2) -> Path:
    """Build ``out`` (an .fmu, FMI ``fmi_version``.0 Co-Simulation) for ``arm`` from ``source_dir``.

    ``fk_dir`` holds ``arm_servo_fk.c/.h`` (generated here when None). The model
    identifier is :func:`model_identifier` of the arm; the start values are the arm's
    (:func:`pipeline.fmu.servo.model.fmu_parameters`), both in the model description and
    compiled into the binary. The GUID is a hash of the sources and the model
    description, so any change in either gives a new GUID and a different archive.
    """
    arm = load_arm(arm) if isinstance(arm, str) else arm
    source_dir, out = Path(source_dir), Path(out)
    with tempfile.TemporaryDirectory(prefix="arm_servo_fk_") as tmp:
        if fk_dir is None:
            fk_dir = tmp
            generate_fk_c(fk_dir)
        files = {f: source_dir / f for f in MODEL_SOURCES}
        files.update({f: Path(fk_dir) / f for f in (f"{FK_NAME}.c", f"{FK_NAME}.h")})
        params = fmu_parameters(arm, servo)
        package_fmu(out, fmi_version=fmi_version, identifier=model_identifier(arm.name),
                    description=arm_description(arm), var=variables(arm, params), model_files=files,
                    step_size=step_size, stop_time=stop_time, model_dir=source_dir,
                    doc_context={"arm": arm, "servo": servo})
    return out


def fmu_sha256(path: str | Path) -> str:
    """SHA-256 of an FMU file (hex)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()
