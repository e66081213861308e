"""planarize, dualize, vsa, spaceframe, pointfold and zome from Python, checked independently
(planarity measured in numpy from the returned coordinates) and against the CLI."""
import json
import subprocess

import numpy as np
import pytest

import facet


def quad_planarity(V, F):
    """delta_PQ,n of each quad (Section 4.3): distance between the diagonals over the mean
    diagonal length, computed here in numpy, not by facet."""
    out = []
    for a, b, c, d in F:
        p, q = V[a], V[c]
        r, s = V[b], V[d]
        u, v, w = q - p, s - r, p - r
        n = np.cross(u, v)
        dist = abs(np.dot(w, n)) / np.linalg.norm(n)
        out.append(dist / (0.5 * (np.linalg.norm(u) + np.linalg.norm(v))))
    return np.array(out)


def test_planarize_a_twisted_grid_below_1e9_measured_in_numpy():
    mesh = facet.generate("quad-grid", resolution=6)
    stages = []
    out, report = facet.planarize(mesh, progress=lambda stage, fraction: stages.append((stage, fraction)))
    before = quad_planarity(mesh.V, mesh.faces)
    after = quad_planarity(out.V, out.faces)
    assert before.max() > 1e-3
    assert after.max() < 1e-9
    assert np.array_equal(out.faces, mesh.faces)
    assert report["status"] == "ok"
    assert report["quality"]["verified_max_planarity"] < 1e-9
    assert report["options"]["weights"] == "HLL"
    assert stages, "the progress callback was never called"
    assert all(isinstance(s, str) and isinstance(f, float) for s, f in stages)


def test_planarize_keeps_fixed_vertices_bit_exact():
    mesh = facet.generate("quad-grid", resolution=5)
    out, _ = facet.planarize(mesh, fixed=[0, 7])
    assert np.array_equal(out.V[[0, 7]], mesh.V[[0, 7]])


def test_planarize_equals_the_cli(tmp_path, cli):
    mesh = facet.generate("quad-grid", resolution=6)
    src = tmp_path / "grid.obj"
    facet.write(str(src), mesh)
    cli_out, cli_report = tmp_path / "cli.obj", tmp_path / "cli.json"
    subprocess.run([cli, "planarize", str(src), "-o", str(cli_out), "--quiet", "--report", str(cli_report)],
                   check=True)
    py_out, report = facet.planarize(facet.read(str(src)))
    py_path = tmp_path / "py.obj"
    facet.write(str(py_path), py_out)
    assert py_path.read_text() == cli_out.read_text()
    cli_json = json.loads(cli_report.read_text())
    assert report["solver"]["iterations"] == cli_json["solver"]["iterations"]
    assert report["quality"]["after"] == cli_json["quality"]["after"]


def test_solver_failure_raises_solver_error():
    mesh = facet.generate("quad-grid", resolution=6)
    with pytest.raises(facet.SolverError, match="planarize"):
        facet.planarize(mesh, solver="ipopt", max_iterations=1)


def test_bad_options_raise_input_error():
    mesh = facet.generate("quad-grid", resolution=4)
    with pytest.raises(facet.InputError, match="preset"):
        facet.planarize(mesh, weights="XYZ")
    with pytest.raises(facet.InputError, match="solver"):
        facet.planarize(mesh, solver="magic")
    with pytest.raises(facet.InputError):
        facet.planarize(mesh, fixed=[10**6])


def test_a_failing_progress_callback_stops_the_call_with_its_exception():
    mesh = facet.generate("quad-grid", resolution=6)

    def boom(stage, fraction):
        raise ValueError("stop here")

    with pytest.raises(ValueError, match="stop here"):
        facet.planarize(mesh, progress=boom)


def test_dualize_gives_planar_faces():
    mesh = facet.generate("icosphere", resolution=2)
    dual, report = facet.dualize(mesh)
    assert dual.n_faces == mesh.n_vertices
    assert report["quality"]["verified_max_planarity"] < 1e-9
    for face in dual.faces:
        P = dual.V[face]
        c = P.mean(axis=0)
        _, s, vt = np.linalg.svd(P - c)
        assert s[-1] / np.linalg.norm(P - c, axis=1).max() < 1e-8


def test_vsa_panels_cover_every_face():
    mesh = facet.generate("shell-roof", resolution=10)
    panels, report = facet.vsa(mesh, proxies=8)
    assert panels.n_faces >= 8
    assert report["fabrication"]["buildable"] is True
    assert sorted(set(report["face_cluster"])) == list(range(8))
    assert len(report["face_cluster"]) == mesh.n_faces


def test_spaceframe_arrays():
    mesh = facet.generate("hemisphere", resolution=4)
    frame = facet.spaceframe(mesh, offset=0.15)
    assert frame.nodes.shape[1] == 3
    assert frame.struts.shape[1] == 2
    assert frame.struts[:, 0].max() < mesh.n_vertices
    assert frame.struts[:, 1].max() < frame.nodes.shape[0]
    # Every dual face lies in its vertex's plane n . (x - v) = h (checked from the returned arrays).
    V = mesh.V
    for face, v in zip(frame.dual_faces, frame.dual_face_vertex):
        n, h = frame.plane_normals[v], frame.plane_offsets[v]
        assert np.abs((frame.nodes[face] - V[v]) @ n - h).max() < 1e-8


def test_pointfold_dies_and_apexes():
    mesh = facet.generate("hemisphere", resolution=3)
    pf = facet.pointfold(mesh)
    assert pf.apexes.shape == (mesh.n_faces, 3)
    assert pf.die.shape == (mesh.n_faces,)
    assert pf.die_angles.shape == (pf.report["result"]["unique_dies"], 3)
    assert pf.report["result"]["unique_dies"] < mesh.n_faces
    # The apex angles at the apex (Eq. 7.3) of every element equal its die's, up to the cyclic order.
    V, F = mesh.V, mesh.faces
    for t in range(mesh.n_faces):
        a = pf.apexes[t]
        angles = []
        for k in range(3):
            p, q = V[F[t][k]] - a, V[F[t][(k + 1) % 3]] - a
            angles.append(np.arccos(np.dot(p, q) / np.linalg.norm(p) / np.linalg.norm(q)))
        die = pf.die_angles[pf.die[t]]
        best = min(np.abs(np.roll(angles, s) - die).max() for s in range(3))
        assert best < 1e-6


def test_zome_read_check_bom(tmp_path, data_dir):
    model = facet.zome.read(str(data_dir / "zome" / "bunny_zimmer2014.vef"))
    assert model.nodes.shape == (392, 3)
    assert model.struts.shape == (968, 2)
    result = facet.zome.check(model)
    assert result["valid"] is True
    bom = facet.zome.bom(model)
    assert bom["BALL"] == 392
    assert sum(v for k, v in bom.items() if k != "BALL") == 968
    out = tmp_path / "bunny.zome.json"
    facet.zome.write(str(out), model)
    again = facet.zome.read(str(out))
    assert np.array_equal(again.nodes_exact, model.nodes_exact)


def unit_cube_model(path):
    """A cube of short blue struts (b0 = 1 along the axes) in facet's .zome.json."""
    nodes = [[0, 2 * (i & 1), 0, 2 * ((i >> 1) & 1), 0, 2 * ((i >> 2) & 1)] for i in range(8)]
    edges = [(0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7), (0, 4), (1, 5), (2, 6), (3, 7)]
    faces = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
    path.write_text(json.dumps({"format": "facet.zome", "version": 1, "nodes": nodes,
                                "struts": [{"nodes": list(e)} for e in edges], "faces": faces}))


def test_zome_model_of_a_cube(tmp_path):
    unit_cube_model(tmp_path / "cube.zome.json")
    model = facet.zome.read(str(tmp_path / "cube.zome.json"))
    assert np.array_equal(model.nodes, [[i & 1, (i >> 1) & 1, (i >> 2) & 1] for i in range(8)])
    assert model.strut_parts == ["B1"] * 12
    result = facet.zome.check(model)
    assert result["valid"] is True and result["closed"] is True
    assert facet.zome.bom(model) == {"B1": 12, "BALL": 8}
    facet.zome.write(str(tmp_path / "cube.vef"), model)
    assert np.array_equal(facet.zome.read(str(tmp_path / "cube.vef")).nodes_exact, model.nodes_exact)


def test_zome_bad_file_raises_input_error(tmp_path):
    bad = tmp_path / "bad.zome.json"
    bad.write_text('{"format": "facet.zome", "version": 1, "nodes": [[1, 2, 3]], "struts": []}')
    with pytest.raises(facet.InputError, match="6 integers"):
        facet.zome.read(str(bad))


def test_ctrl_c_stops_a_solve_with_keyboard_interrupt():
    import signal
    import threading
    import time

    mesh = facet.generate("quad-grid", resolution=60)  # 3600 quads: several seconds of solving
    timer = threading.Timer(0.5, lambda: signal.raise_signal(signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            facet.planarize(mesh, solver="ipopt")
    finally:
        timer.cancel()
    assert time.monotonic() - start < 60


def test_long_calls_release_the_gil():
    import threading

    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(1)
            done.wait(0.01)

    worker = threading.Thread(target=count)
    worker.start()
    try:
        facet.dualize(facet.generate("icosphere", resolution=4))  # 5120 triangles
    finally:
        done.set()
        worker.join()
    assert len(ticks) > 5
