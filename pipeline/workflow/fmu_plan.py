"""The FMU check a run builds (config ``studies``): pipeline/rules/fmu_check.smk and
fmu_dynamics.smk. On the top floor: it reads the config's studies and codesign cases as
well as the FMU helpers of :mod:`pipeline.fmu.workflow`.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Iterable

from pipeline.core.config import ROOT, ConfigError
from pipeline.fmu.workflow import manifests_by_study


@dataclass(frozen=True)
class FmuPlan:
    """What the FMU check of a run builds (pipeline/rules/fmu_check.smk, fmu_dynamics.smk).

    FMU studies are the keys of :func:`manifests_by_study` (``apple_pick``, ``codesign_<case>``).
    Servo FMUs are built for the arms whose motions are checked and the arms verified;
    dynamics FMUs for the arms whose torque verdicts run and the configured dynamics arms;
    no FMU of any other arm.
    """
    manifests: dict[str, str]  # FMU study -> manifest path, co-simulated through the servo FMU
    arms: dict[str, str]  # FMU study -> arm of its motions
    verify_arms: tuple[str, ...]  # servo FMUs verified (FMU FK vs the pipeline's FK)
    reference: bool  # the servo model against the stored scipy reference (apple6's FMU)
    torque_arms: dict[str, str]  # FMU study -> arm, for the studies with a torque verdict
    torque_skipped: dict[str, str]  # FMU study -> why it has no torque verdict
    dynamics_verify_arms: tuple[str, ...]  # dynamics FMUs verified

    @property
    def servo_arms(self) -> list[str]:
        """Arms whose servo FMU is built."""
        return list(dict.fromkeys([*self.verify_arms, *self.arms.values()]))

    @property
    def dynamics_arms(self) -> list[str]:
        """Arms whose dynamics FMU is built."""
        return list(dict.fromkeys([*self.dynamics_verify_arms, *self.torque_arms.values()]))

    @property
    def runs(self) -> bool:
        """Whether the run has an FMU check at all (then its summary is a target)."""
        return bool(self.manifests or self.verify_arms or self.reference)


def fmu_plan(config: dict, studies: Iterable[str], results: str) -> FmuPlan:
    """The FMU check of a validated ``config`` that runs ``studies`` (its ``studies`` list).

    With ``fmu_check`` selected: the configured manifests of the selected studies, the servo
    FMUs of every arm in ``arms`` verified, the scipy reference, the dynamics FMUs of
    ``fmu_check.dynamics.arms`` verified. With ``codesign`` selected: each case's motions, its
    arm's servo FMU verified, and, when the arm file has motors, its dynamics FMU verified and
    the torque verdict; a kinematics-only arm's torque check is skipped with the reason
    (:func:`pipeline.codesign.settings.torque_check_runs`, ``TORQUE_SKIPPED``).
    """
    from casadi_models.arm_files import load_arm
    from pipeline.toolkit.objectives import TORQUE_SKIPPED, torque_check_runs

    studies = set(studies)
    cfg = config["fmu_check"]
    cases = config.get("codesign", {}).get("cases", []) if "codesign" in studies else []
    paper = [m for m in cfg["manifests"] if Path(m).parts[0] in studies] if "fmu_check" in studies else []
    manifests = manifests_by_study(paper + [f"codesign/{c['name']}/trajectories/manifest.json" for c in cases],
                                   results)
    arms = {}
    for key in manifests:
        section = config.get(key)
        arms[key] = section["arm"] if isinstance(section, dict) and isinstance(section.get("arm"), str) else None
    for c in cases:
        arms[f"codesign_{c['name']}"] = c["arm"]
    unknown = [k for k, a in arms.items() if a is None]
    if unknown:
        raise ConfigError(f"config: field 'fmu_check.manifests': no arm known for the motions of {unknown} "
                          "(a study's section needs a field 'arm')")
    verify = [*config["arms"]] if "fmu_check" in studies else []
    verify += [c["arm"] for c in cases]
    torque_arms, skipped = {}, {}
    missing = {a: None if torque_check_runs({"arm": a}) else TORQUE_SKIPPED.format(arm=a, path=_shown(load_arm(a).path))
               for a in dict.fromkeys(arms.values())}
    for key, arm in arms.items():
        if missing[arm]:
            skipped[key] = missing[arm]
        else:
            torque_arms[key] = arm
    dyn_verify = [*cfg["dynamics"]["arms"]] if "fmu_check" in studies else []
    dyn_verify += [a for a in (c["arm"] for c in cases) if not missing[a]]
    return FmuPlan(manifests=manifests, arms=arms, verify_arms=tuple(dict.fromkeys(verify)),
                   reference="fmu_check" in studies, torque_arms=torque_arms, torque_skipped=skipped,
                   dynamics_verify_arms=tuple(dict.fromkeys(dyn_verify)))


def _shown(path) -> str:
    """A file as the summary names it: relative to the workflow root when inside it."""
    p = Path(path).resolve()
    return p.relative_to(ROOT).as_posix() if p.is_relative_to(ROOT) else str(path)
