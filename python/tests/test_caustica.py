"""The Python module against the command line it mirrors (ctest python.module).

Assets are baked by `caustica bake` from the tests' tiny scenes (a grid, a wavefront and a compact
wavefront asset of the glass ball), then looked up both ways: `caustica query` prints each value
with nine significant digits, which a float32 survives exactly, so the module's lookups must equal
the printed values to the bit, for every method, at random points and at points inside the
caustic (where a lookup is non-zero: a test of zeros would pass for anything).
"""
import json
import os
import subprocess
import threading

import numpy as np
import pytest

import caustica

CLI = os.environ["CAUSTICA_CLI"]
DATA = os.environ["CAUSTICA_TEST_DATA"]
OUT = os.environ["CAUSTICA_TEST_OUT"]
LIGHT = (0.3, 0.5, 0.8)
SCENES = ["tiny_sphere", "tiny_wavefront", "tiny_compact"]


def run(*args, stdin=None):
    return subprocess.run([CLI, *args], input=stdin, capture_output=True, text=True)


@pytest.fixture(scope="module", params=SCENES)
def asset_path(request):
    os.makedirs(OUT, exist_ok=True)
    path = os.path.join(OUT, request.param + ".caustic")
    r = run("bake", os.path.join(DATA, request.param + ".json"), "-o", path, "--quiet")
    assert r.returncode == 0, r.stderr
    return path


def query_points(seed=3, count=400):
    """Half random in the volume, half behind the ball along the light, facing it: lit."""
    rng = np.random.default_rng(seed)
    light = np.array(LIGHT) / np.linalg.norm(LIGHT)
    random = rng.uniform(-2.8, 2.8, size=(count // 2, 3))
    depth = rng.uniform(1.2, 2.8, size=(count - count // 2, 1))
    side = rng.normal(scale=0.15, size=(count - count // 2, 3))
    behind = -depth * light + side
    points = np.vstack([random, behind]).astype(np.float32)
    normals = np.vstack([rng.normal(size=(count // 2, 3)),
                         np.tile(light, (count - count // 2, 1)) + rng.normal(scale=0.2, size=(count - count // 2, 3))])
    return points, normals.astype(np.float32)


def cli_lookups(path, points, normals, method):
    lines = "".join("%.9g %.9g %.9g %.9g %.9g %.9g\n" % (*p, *n) for p, n in zip(points.tolist(), normals.tolist()))
    r = run("query", path, "--light", ",".join(map(str, LIGHT)), "--method", method, stdin=lines)
    assert r.returncode == 0, r.stderr
    return np.array([[float(v) for v in line.split()] for line in r.stdout.splitlines()], dtype=np.float32)


@pytest.mark.parametrize("method", ["rotated", "nearest", "blend"])
def test_lookups_equal_caustica_query_to_the_bit(asset_path, method):
    asset = caustica.Asset(asset_path)
    points, normals = query_points()
    frame = asset.prepare(LIGHT, method=method)
    ours = asset.lookup(frame, points, normals)
    theirs = cli_lookups(asset_path, points, normals, method)
    assert ours.dtype == np.float32 and ours.shape == (len(points), 3)
    assert np.array_equal(ours.view(np.uint32), theirs.view(np.uint32))
    assert np.count_nonzero(ours.max(axis=1)) > len(points) // 8, "too few lit points to compare"
    # float64 input is converted to float32 first: the same values.
    assert np.array_equal(asset.lookup(frame, points.astype(np.float64), normals.astype(np.float64)), ours)


def test_info_agrees_with_caustica_info(asset_path):
    info = caustica.Asset(asset_path).info
    cli = json.loads(run("info", asset_path).stdout)
    for key in ["light_samples", "geodesic_level", "volume_type", "encoding", "bounding_radius", "metres_per_unit", "material",
                "volume_radius", "max_bounces", "fresnel", "seed"]:
        assert info[key] == cli[key], key
    assert list(info["centre"]) == cli["centre"] and list(info["ior"]) == cli["ior"]
    assert info["beams"] == (cli["volume_type"] == "wavefront")


def test_threads_look_up_alike(asset_path):
    """The GIL is released in lookups: four threads at once give the one thread's values."""
    asset = caustica.Asset(asset_path)
    frame = asset.prepare(LIGHT)
    points, normals = query_points(seed=11, count=2000)
    want = asset.lookup(frame, points, normals)
    got = [None] * 4

    def work(k):
        got[k] = asset.lookup(frame, points, normals)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for g in got:
        assert np.array_equal(g, want)


def test_bad_input_is_one_error_line(tmp_path):
    with pytest.raises(caustica.Error, match="nope.caustic"):
        caustica.Asset(str(tmp_path / "nope.caustic"))
    junk = tmp_path / "junk.caustic"
    junk.write_bytes(b"not an asset at all" * 10)
    with pytest.raises(caustica.Error) as e:
        caustica.Asset(str(junk))
    assert "\n" not in str(e.value)
    assert issubclass(caustica.Error, ValueError)


def test_bad_arguments_are_errors(asset_path):
    asset = caustica.Asset(asset_path)
    frame = asset.prepare(LIGHT)
    ok = np.zeros((2, 3), np.float32)
    up = np.tile(np.float32([0, 1, 0]), (2, 1))
    for points, normals, what in [(np.zeros((2, 2)), up, "points"), (ok, np.zeros((3, 3)), "as many rows"),
                                  (ok, np.zeros((2, 3)), "normal 0"), ("text", up, "points")]:
        with pytest.raises(caustica.Error, match=what):
            asset.lookup(frame, points, normals)
    with pytest.raises(caustica.Error, match="method"):
        asset.prepare(LIGHT, method="sharpest")
    with pytest.raises(caustica.Error, match="light"):
        asset.prepare((0, 0, 0))
    with pytest.raises(caustica.Error, match="uniform scale"):
        asset.prepare(LIGHT, pose=np.diag([1.0, 2.0, 1.0, 1.0]))
    with pytest.raises(caustica.Error, match="4 x 4"):
        asset.prepare(LIGHT, pose=np.eye(3))
    assert asset.lookup(frame, np.zeros((0, 3)), np.zeros((0, 3))).shape == (0, 3)


def test_a_pose_moves_the_caustic_with_the_object(asset_path):
    """A translated pose looks up at translated points what the identity does (the same frame maths)."""
    asset = caustica.Asset(asset_path)
    points, normals = query_points(seed=5)
    pose = np.eye(4)
    pose[:3, 3] = [2.0, -1.0, 0.5]
    here = asset.lookup(asset.prepare(LIGHT), points, normals)
    there = asset.lookup(asset.prepare(LIGHT, pose=pose), points + pose[:3, 3].astype(np.float32), normals)
    # Float rounding of the moved points (1e-7 of them) is all that differs; a wavefront lookup is
    # discontinuous at a beam's edge, so a point that close to one may fall on its other side.
    close = np.isclose(here, there, rtol=1e-4, atol=1e-6 * here.max()).all(axis=1)
    assert here.max() > 0 and close.mean() >= 0.99


# Facing the light 2 radii behind the ball, inside the wavefront assets' reach (3 radii).
PLANE = dict(centre=tuple(-2.0 * np.array(LIGHT) / np.linalg.norm(LIGHT)), normal=LIGHT, up=(0.0, 0.0, 1.0), extent=1.2, res=24)


def read_csv_image(path, res):
    return np.loadtxt(path, delimiter=",", dtype=np.float64).astype(np.float32).reshape(res, res, 3)


def cli_render(path, tmp_path, extra=()):
    p = PLANE
    out = str(tmp_path / "render.csv")
    r = run("render", path, "--light", ",".join(map(str, LIGHT)), "--plane", ",".join(map(str, (*p["centre"], *p["normal"]))),
            "--up", ",".join(map(str, p["up"])), "--extent", str(p["extent"]), "--res", str(p["res"]), "-o", out, *extra)
    assert r.returncode == 0, r.stderr
    return read_csv_image(out, p["res"])


@pytest.mark.parametrize("spp,point_lookups", [(1, False), (4, True), (3, True)])
def test_light_maps_equal_caustica_render_to_the_bit(asset_path, tmp_path, spp, point_lookups):
    """The exact map of a wavefront frame, or point lookups at sub-samples (a square number of
    them on a grid, any other a Hammersley set), as `caustica render` writes it (CSV: 9 digits)."""
    asset = caustica.Asset(asset_path)
    if point_lookups and not asset.info["beams"] and spp == 3:
        pytest.skip("a grid asset's map is point lookups already: the spp = 4 case covers it")
    frame = asset.prepare(LIGHT)
    ours = asset.light_map(frame, **PLANE, spp=spp, point_lookups=point_lookups)
    extra = ["--spp", str(spp)] + (["--point-lookups"] if point_lookups and asset.info["beams"] else [])
    theirs = cli_render(asset_path, tmp_path, extra)
    assert ours.shape == (PLANE["res"], PLANE["res"], 3) and ours.dtype == np.float32
    assert np.array_equal(ours.view(np.uint32), theirs.view(np.uint32))
    assert np.count_nonzero(ours.max(axis=2)) > PLANE["res"], "the caustic must be on the plane"


@pytest.mark.parametrize("block", [1, 4])
def test_compare_equals_caustica_compare(asset_path, tmp_path, block):
    """The metrics of the rotated map against the nearest one: the values `caustica compare` prints."""
    asset = caustica.Asset(asset_path)
    a = asset.light_map(asset.prepare(LIGHT, method="rotated"), **PLANE)
    b = asset.light_map(asset.prepare(LIGHT, method="nearest"), **PLANE)
    files = []
    for name, im in (("a", a), ("b", b)):
        files.append(str(tmp_path / (name + ".csv")))
        np.savetxt(files[-1], im.reshape(PLANE["res"], -1), fmt="%.9g", delimiter=",")
    r = run("compare", *files, "--block", str(block))
    assert r.returncode == 0, r.stderr
    cli = json.loads(r.stdout.strip().splitlines()[-1])
    ours = caustica.compare(a, b, block=block)
    for key in ["rel_l1", "rel_l2", "max_abs", "psnr", "energy_ratio"]:
        assert ours[key] == (cli[key] if cli[key] is not None else float("inf")), key  # (JSON writes inf as null)
    assert ours["rel_l1"] > 0
    with pytest.raises(caustica.Error, match="does not divide"):
        caustica.compare(a, b, block=5)
    with pytest.raises(caustica.Error, match="same size"):
        caustica.compare(a, b[:8], block=1)


def test_reference_equals_caustica_reference_to_the_bit(tmp_path):
    """The brute force of the ball's scene onto the plane: the CLI's image for the same photons and
    seed, for one thread and for all (the reference is the same for any thread count)."""
    scene = os.path.join(DATA, "tiny_sphere.json")
    p = PLANE
    ours = caustica.reference(scene, LIGHT, **p, photons=200000, seed=7)
    one = caustica.reference(scene, LIGHT, **p, photons=200000, seed=7, threads=1)
    out = str(tmp_path / "ref.csv")
    r = run("reference", scene, "--light", ",".join(map(str, LIGHT)), "--plane", ",".join(map(str, (*p["centre"], *p["normal"]))),
            "--up", ",".join(map(str, p["up"])), "--extent", str(p["extent"]), "--res", str(p["res"]), "--photons", "200000",
            "--seed", "7", "--quiet", "-o", out)
    assert r.returncode == 0, r.stderr
    theirs = read_csv_image(out, p["res"])
    assert np.array_equal(ours.view(np.uint32), theirs.view(np.uint32))
    assert np.array_equal(one, ours)
    assert np.count_nonzero(ours.max(axis=2)) > p["res"]
    with pytest.raises(caustica.Error, match="nope.json"):
        caustica.reference(str(tmp_path / "nope.json"), LIGHT, **p, photons=10)


def test_spp_on_an_exact_wavefront_map_is_refused(asset_path, tmp_path):
    """A wavefront map is the exact mean over each pixel: sub-samples only with point lookups, in
    the module and in `caustica render` alike (never silently ignored)."""
    asset = caustica.Asset(asset_path)
    frame = asset.prepare(LIGHT)
    if not asset.info["beams"]:
        assert asset.light_map(frame, **PLANE, spp=4).shape == (PLANE["res"], PLANE["res"], 3)
        return
    with pytest.raises(caustica.Error, match="point_lookups"):
        asset.light_map(frame, **PLANE, spp=4)
    p = PLANE
    r = run("render", asset_path, "--light", ",".join(map(str, LIGHT)), "--plane", ",".join(map(str, (*p["centre"], *p["normal"]))),
            "--up", "0,0,1", "--extent", "1", "--res", "8", "--spp", "4", "-o", str(tmp_path / "x.csv"))
    assert r.returncode == 2 and "--point-lookups" in r.stderr and r.stderr.count("\n") == 1
    assert not (tmp_path / "x.csv").exists()
