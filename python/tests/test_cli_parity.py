"""pointfold, zome.approx and zome.panel from Python against the CLI on the same input: the same
files written both ways, and the same report (every key and value but the timings and what is
about files). Plus the checks of their results that do not go through facet's own code."""
import json
import math
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import facet

# Measured times, memory and what only a CLI run has (its files, command, version).
VARYING = {"timings", "times", "seconds", "total_seconds", "peak_memory_mib", "energy_series",
           "resident_mib_after_phase_one"}
CLI_ONLY = {"command", "facet_version", "files_written"}


def without(value, keys):
    """`value` with the dict entries named in `keys` removed at every depth."""
    if isinstance(value, dict):
        return {k: without(v, keys) for k, v in value.items() if k not in keys}
    if isinstance(value, list):
        return [without(v, keys) for v in value]
    return value


def assert_same_report(py_report, cli_report, ignore=()):
    cli = without(cli_report, VARYING | CLI_ONLY | set(ignore))
    py = without(py_report, VARYING | set(ignore))
    assert sorted(py) == sorted(cli)
    for key in cli:
        assert py[key] == cli[key], key


def run_cli(cli, *args):
    subprocess.run([cli, *map(str, args), "--quiet"], check=True)


# ---- pointfold ------------------------------------------------------------------------------

def elements_csv(pf):
    """elements.csv in the CLI's format, written here from the returned arrays (%.17g)."""
    rows = ["face,die,apex_x,apex_y,apex_z,height,prescribed_height"]
    for t in range(len(pf.die)):
        numbers = (*pf.apexes[t], pf.heights[t], pf.prescribed_heights[t])
        rows.append(",".join([str(t), str(pf.die[t])] + ["%.17g" % x for x in numbers]))
    return "\n".join(rows) + "\n"


def dies_csv(pf):
    counts = np.bincount(pf.die, minlength=len(pf.die_angles))
    rows = ["die,alpha0_deg,alpha1_deg,alpha2_deg,elements"]
    for d, angles in enumerate(pf.die_angles):
        rows.append(",".join([str(d)] + ["%.17g" % (a * 180 / math.pi) for a in angles] + [str(counts[d])]))
    return "\n".join(rows) + "\n"


def test_pointfold_equals_the_cli(tmp_path, cli):
    src = tmp_path / "hemisphere.obj"
    facet.write(str(src), facet.generate("hemisphere", resolution=3))
    run_cli(cli, "pointfold", src, "-o", tmp_path / "cli", "--report", tmp_path / "cli.json")
    pf = facet.pointfold(facet.read(str(src)))
    (tmp_path / "elements.csv").write_text(elements_csv(pf))
    (tmp_path / "dies.csv").write_text(dies_csv(pf))
    assert (tmp_path / "elements.csv").read_text() == (tmp_path / "cli" / "elements.csv").read_text()
    assert (tmp_path / "dies.csv").read_text() == (tmp_path / "cli" / "dies.csv").read_text()
    assert pf.elements_csv == (tmp_path / "cli" / "elements.csv").read_text()
    cli_report = json.loads((tmp_path / "cli.json").read_text())
    assert cli_report["input"].pop("file") == str(src)
    assert_same_report(pf.report, cli_report)
    assert pf.report["fabrication"]["buildable"] is True
    assert pf.report["result"]["unique_dies"] == len(pf.die_angles)


def test_pointfold_options_reach_the_report():
    mesh = facet.generate("hemisphere", resolution=3)
    pf = facet.pointfold(mesh, height=0.05, tolerance_rel=0.05, centricity_rel=0.3, center="barycenter",
                         collision_prevention=False, memory="500M", dissolve=0)
    o = pf.report["options"]
    assert o["height"] == 0.05 and o["tolerance"] == pytest.approx(0.0025)
    assert o["center"] == "barycenter" and o["collision_prevention"] is False
    assert o["memory_budget_bytes"] == 500 * 1024 * 1024 and o["dissolve_max"] == 0
    assert np.all(pf.prescribed_heights == 0.05)
    # Every apex within the height band, measured here: distance from the base plane.
    V, F = mesh.V, mesh.faces
    for t in range(mesh.n_faces):
        a, b, c = V[F[t]]
        n = np.cross(b - a, c - a)
        h = np.dot(pf.apexes[t] - a, n / np.linalg.norm(n))
        assert abs(abs(h) - 0.05) <= 0.0025 * (1 + 1e-9)


def test_pointfold_bad_options_raise_input_error():
    mesh = facet.generate("hemisphere", resolution=2)
    with pytest.raises(facet.InputError, match="memory"):
        facet.pointfold(mesh, memory="5X")
    with pytest.raises(facet.InputError, match="isf"):
        facet.pointfold(mesh, isf=(50, 20))
    with pytest.raises(facet.InputError, match="center"):
        facet.pointfold(mesh, center="middle")
    with pytest.raises(facet.TopologyError, match="triangle"):
        facet.pointfold(facet.generate("quad-grid", resolution=3))


def pit():
    """Six triangles around a vertex far below their rim: no valid apex exists for any."""
    V = [[0, 0, -10]] + [[math.cos(i * math.pi / 3), math.sin(i * math.pi / 3), 0] for i in range(6)]
    return facet.Mesh(np.array(V, dtype=float), [[0, 1 + i, 1 + (i + 1) % 6] for i in range(6)])


def test_pointfold_custom_elements_fail_with_the_report_unless_allowed():
    small = dict(prism_level=4, max_level=8, phase_one_level=3)
    with pytest.raises(facet.SolverError, match="custom_elements") as failure:
        facet.pointfold(pit(), **small)
    report = failure.value.report
    assert report["status"] == "failed" and report["fabrication"]["buildable"] is False
    assert sorted(e["face"] for e in report["custom_elements"]) == list(range(6))
    pf = facet.pointfold(pit(), allow_custom=True, **small)
    assert not pf.valid.any()
    assert pf.report["result"]["custom_dies"] == 6


# ---- zome approx ----------------------------------------------------------------------------

# Reproducible: one thread, a seed, and a proposal limit that ends the run before the clock.
APPROX = dict(nodes=100, threads=1, seed=3, max_proposals=3000, time_limit=120)


def approx_cli_args(options):
    args = []
    for key, value in options.items():
        args += ["--" + key.replace("_", "-"), value]
    return args


@pytest.mark.parametrize("shape", ["icosphere", "torus"])
def test_zome_approx_equals_the_cli(tmp_path, cli, shape):
    src = tmp_path / f"{shape}.obj"
    facet.write(str(src), facet.generate(shape))
    run_cli(cli, "zome", "approx", src, "-o", tmp_path / "cli.zome.json", "--report", tmp_path / "cli.json",
            *approx_cli_args(APPROX))
    model, report = facet.zome.approx(facet.read(str(src)), **APPROX)
    facet.zome.write(str(tmp_path / "py.zome.json"), model)
    assert (tmp_path / "py.zome.json").read_text() == (tmp_path / "cli.zome.json").read_text()
    cli_report = json.loads((tmp_path / "cli.json").read_text())
    assert cli_report.pop("input") == str(src)
    assert_same_report(report, cli_report)
    assert report["status"] == "max_proposals"
    genus = 0 if shape == "icosphere" else 1
    assert report["genus"] == {"input": genus, "initial": genus, "output": genus}


def test_zome_approx_model_is_a_closed_zome_mesh_of_the_input_genus():
    mesh = facet.generate("torus")
    model, report = facet.zome.approx(mesh, **APPROX)
    # Euler characteristic from the returned arrays: V - E + F = 2 - 2g with g = 1.
    assert len(model.nodes) - len(model.struts) + len(model.faces) == 0
    # Closed: every strut borders exactly two faces.
    edges = {}
    for face in model.faces:
        for a, b in zip(face, face[1:] + face[:1]):
            edges[frozenset((a, b))] = edges.get(frozenset((a, b)), 0) + 1
    assert set(edges.values()) == {2}
    assert edges.keys() == {frozenset(s) for s in model.struts.tolist()}
    assert all(p for p in model.strut_parts), "every strut is a Zome vector"
    assert facet.zome.check(model)["valid"] is True
    assert report["options"]["seed"] == 3 and report["options"]["threads"] == 1


def test_zome_approx_continues_from_an_initial_model():
    sphere = facet.generate("icosphere")
    first, _ = facet.zome.approx(sphere, **APPROX)
    options = dict(APPROX)
    del options["nodes"]
    second, report = facet.zome.approx(sphere, init=first, **options)
    assert report["options"]["init"] == "model"
    assert "voxelization" not in report
    assert report["initial_model"]["nodes"] == len(first.nodes)
    assert facet.zome.check(second)["valid"] is True
    with pytest.raises(facet.InputError, match="init"):
        facet.zome.approx(sphere, init=first, nodes=60)


def test_zome_approx_rejects_bad_input():
    with pytest.raises(facet.TopologyError):
        facet.zome.approx(facet.generate("hemisphere"), nodes=60)
    with pytest.raises(facet.InputError, match="b1 or nodes"):
        facet.zome.approx(facet.generate("icosphere"), b1=0.3, nodes=60)
    with pytest.raises(facet.InputError, match="--b1 L or --nodes N"):
        facet.zome.approx(facet.generate("icosphere"))


def test_zome_approx_progress_and_ctrl_c():
    stages = []
    timers = []

    def progress(stage, fraction):
        stages.append(stage)
        if stage == "anneal" and not timers:  # Ctrl-C half a second into the annealing
            timers.append(threading.Timer(0.5, lambda: signal.raise_signal(signal.SIGINT)))
            timers[0].start()

    start = time.monotonic()
    try:
        with pytest.raises(KeyboardInterrupt):
            facet.zome.approx(facet.generate("icosphere"), nodes=60, threads=1, time_limit=120,
                              progress=progress)
    finally:
        for t in timers:
            t.cancel()
    assert timers, "the annealing never reported progress"
    assert time.monotonic() - start < 60
    assert stages[0] == "scale"


# ---- zome panel -----------------------------------------------------------------------------

def test_zome_panel_equals_the_cli(tmp_path, cli):
    src = tmp_path / "hemisphere.obj"
    facet.write(str(src), facet.generate("hemisphere", resolution=4))
    run_cli(cli, "zome", "panel", src, "-o", tmp_path / "cli.zome.json", "--report", tmp_path / "cli.json",
            "--faces", 40, "--threads", 1)
    model, report = facet.zome.panel(facet.read(str(src)), faces=40, threads=1)
    facet.zome.write(str(tmp_path / "py.zome.json"), model)
    assert (tmp_path / "py.zome.json").read_text() == (tmp_path / "cli.zome.json").read_text()
    cli_report = json.loads((tmp_path / "cli.json").read_text())
    assert cli_report.pop("input") == str(src)
    assert_same_report(report, cli_report)
    assert report["verification"]["paneling"]["valid"] is True


def test_zome_panel_faces_are_planar_and_convex():
    stages = []
    model, report = facet.zome.panel(facet.generate("hemisphere", resolution=4), faces=40, threads=1,
                                     progress=lambda stage, fraction: stages.append(stage))
    assert stages and stages[0] == "field"
    assert sum(report["panels_by_type"].values()) == len(model.faces)
    assert report["result"]["table_10_1"]["faces"] == len(model.faces)
    P = model.nodes
    for face in model.faces:
        assert len(face) in (3, 4)
        Q = P[face]
        c = Q.mean(axis=0)
        _, s, vt = np.linalg.svd(Q - c)
        scale = np.linalg.norm(Q - c, axis=1).max()
        assert s[-1] / scale < 1e-9, "planar"
        n = vt[2]
        turns = [np.dot(np.cross(Q[(k + 1) % len(Q)] - Q[k], Q[(k + 2) % len(Q)] - Q[(k + 1) % len(Q)]), n)
                 for k in range(len(Q))]
        assert all(t > 0 for t in turns) or all(t < 0 for t in turns), "strictly convex"


def test_zome_panel_symmetry_mode_and_bad_options():
    mesh = facet.generate("hemisphere", resolution=4)
    model, report = facet.zome.panel(mesh, faces=40, mode="symmetry", plane=(0, 0, 0, 1, 0, 0), threads=1)
    assert report["verification"]["mirror_symmetric"] is True
    assert report["mode_table_10_1"] == "A/S1"
    with pytest.raises(facet.InputError, match="--plane"):
        facet.zome.panel(mesh, faces=40, mode="symmetry")
    with pytest.raises(facet.InputError, match="--mode"):
        facet.zome.panel(mesh, faces=40, mode="mirror")
    with pytest.raises(facet.TopologyError):
        facet.zome.panel(facet.generate("icosphere"), faces=40)
    with pytest.raises(facet.InputError, match="--repair-radius-steps"):
        facet.zome.panel(mesh, faces=40, repair_radius_steps=0)
    _, report = facet.zome.panel(mesh, faces=40, threads=1, repair_radius_steps=2, repair_band=0.5)
    assert report["options"]["repair_radius_steps"] == 2
    assert report["options"]["repair_band"] == 0.5
    assert report["options"]["repair_tabu"] == 2  # the CLI's default
    _, report = facet.zome.panel(mesh, faces=40, threads=1, repair_tabu=0)
    assert report["options"]["repair_tabu"] == 0
    with pytest.raises(facet.InputError, match="--repair-tabu"):
        facet.zome.panel(mesh, faces=40, repair_tabu=-1)
    assert (report["options"]["max_repairs_per_place"], report["options"]["min_coverage"]) == (4, 0.9)
    _, report = facet.zome.panel(mesh, faces=40, threads=1, max_repairs_per_place=1, min_coverage=1.0)
    assert report["options"]["max_repairs_per_place"] == 1
    assert report["status"] == ("complete" if report["result"]["covered_area_fraction"] >= 1.0 else "low_coverage")
    with pytest.raises(facet.InputError, match="--min-coverage"):
        facet.zome.panel(mesh, faces=40, min_coverage=2)
    _, report = facet.zome.panel(mesh, faces=40, threads=1, repair_shuffle=1, repair_lead=-2, seed=7)
    assert (report["options"]["repair_shuffle"], report["options"]["repair_lead"], report["options"]["seed"]) == (1, -2, 7)
    with pytest.raises(facet.InputError, match="--repair-shuffle"):
        facet.zome.panel(mesh, faces=40, repair_shuffle=-1)


def test_zome_panel_prepares_the_input_as_the_cli(tmp_path, cli):
    # Section 10.5: a closed sphere is refused; cut open by a plane it panels, the same both ways.
    src = tmp_path / "sphere.obj"
    facet.write(str(src), facet.generate("icosphere"))
    with pytest.raises(facet.TopologyError, match="--cut-plane"):
        facet.zome.panel(facet.read(str(src)), faces=30, threads=1)
    run_cli(cli, "zome", "panel", src, "-o", tmp_path / "cli.zome.json", "--report", tmp_path / "cli.json",
            "--faces", 30, "--threads", 1, "--cut-plane", "0,0,0,0,0,1", "--component", "largest")
    model, report = facet.zome.panel(facet.read(str(src)), faces=30, threads=1, cut_plane=(0, 0, 0, 0, 0, 1),
                                     component="largest")
    facet.zome.write(str(tmp_path / "py.zome.json"), model)
    assert (tmp_path / "py.zome.json").read_text() == (tmp_path / "cli.zome.json").read_text()
    cli_report = json.loads((tmp_path / "cli.json").read_text())
    cli_report.pop("input")
    assert_same_report(report, cli_report)
    prep = report["preparation"]
    assert prep["cut_faces"] > 0 and prep["boundary_loops"] == 1
    assert report["verification"]["paneling"]["valid"] is True
    # The nodes lie in front of the cut plane (up to the projection's distance to the patch).
    assert model.nodes[:, 2].min() > -0.25 * np.ptp(model.nodes[:, 2])


def test_zome_panel_preparation_options_are_checked():
    mesh = facet.generate("icosphere")
    with pytest.raises(facet.InputError, match="--component"):
        facet.zome.panel(mesh, faces=30, component="smallest")
    with pytest.raises(facet.InputError, match="--cut-plane"):
        facet.zome.panel(mesh, faces=30, cut_plane=(0, 0, 0))
    # fill_holes alone leaves the sphere closed: refused with the hint of Section 10.5.
    with pytest.raises(facet.TopologyError, match="closed"):
        facet.zome.panel(mesh, faces=30, fill_holes=True)
