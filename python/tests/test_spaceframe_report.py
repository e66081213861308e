"""facet.spaceframe's report against the CLI's --report on the same input: both are built by the
library (spaceframe::report_json), so every figure the Python report holds must equal the CLI's,
key by key; timings differ from run to run and are left out."""
import json
import subprocess

import facet

# What only the CLI reports: the command, the files it wrote and their verification from the
# files, its peak memory; and the options of that verification.
CLI_ONLY = {"command", "facet_version", "files_written", "fabrication", "total_seconds", "peak_memory_mib"}
CLI_ONLY_OPTIONS = {"min_strut_fraction", "allow_self_intersections", "allow_close_nodes",
                    "allow_short_struts", "ipopt"}
CLI_ONLY_QUALITY = {"verification_from_files"}
CLI_ONLY_INPUT = {"path", "unused_vertices_dropped"}


def timing(key):
    return key == "times" or key.startswith("seconds")


def compare(py, cli, path, differences):
    """Appends to `differences` every key of `py` (recursively) whose value differs in `cli`."""
    if isinstance(py, dict):
        if not isinstance(cli, dict):
            differences.append(f"{path}: a dict in Python, {cli!r} in the CLI")
            return
        for key, value in py.items():
            if timing(key):
                continue
            if key not in cli:
                differences.append(f"{path}.{key}: absent from the CLI's report")
                continue
            compare(value, cli[key], f"{path}.{key}", differences)
    elif isinstance(py, list) and isinstance(cli, list) and len(py) == len(cli):
        for k, (a, b) in enumerate(zip(py, cli)):
            compare(a, b, f"{path}[{k}]", differences)
    elif py != cli:
        differences.append(f"{path}: {py!r} in Python, {cli!r} in the CLI")


def test_spaceframe_report_equals_the_cli(tmp_path, cli):
    mesh = facet.generate("hemisphere", resolution=4)
    src = tmp_path / "hemisphere.obj"
    facet.write(str(src), mesh)
    out, report_path = tmp_path / "frame", tmp_path / "frame.json"
    subprocess.run([cli, "spaceframe", str(src), "--offset", "0.15", "-o", str(out), "--quiet",
                    "--report", str(report_path)], check=True)
    cli_report = json.loads(report_path.read_text())
    frame = facet.spaceframe(facet.read(str(src)), offset=0.15)
    report = frame.report

    differences = []
    compare(report, cli_report, "report", differences)
    assert differences == []
    # Nothing of the CLI's report is missing from Python's but what only the CLI can say.
    assert set(cli_report) - set(report) == CLI_ONLY
    assert set(cli_report["options"]) - set(report["options"]) == CLI_ONLY_OPTIONS
    assert set(cli_report["quality"]) - set(report["quality"]) == CLI_ONLY_QUALITY
    assert set(cli_report["input"]) - set(report["input"]) == CLI_ONLY_INPUT
    # The figures compared are the solve's, not empty sections.
    assert report["solver"]["iterations"] > 0
    assert report["frame"]["struts"] == len(frame.struts)
