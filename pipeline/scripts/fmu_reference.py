"""Rule fmu_reference: the FMU reproduces its stored scipy reference result."""
from pipeline.core.io import write_json
from pipeline.fmu.servo.figures import plot_reference
from pipeline.fmu.servo.reference import read_reference
from pipeline.fmu.simulate import ServoFMU
from pipeline.fmu.servo.verify import verify_reference
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    with ServoFMU(snakemake.input.fmu) as fmu:
        rec, sim = verify_reference(fmu)
    print(rec)
    write_json(rec, snakemake.output.json)
    plot_reference(read_reference()[1], sim, snakemake.output.figure)
    if not rec["passed"]:
        raise SystemExit(f"reference result not reproduced within tolerance: {rec}")
