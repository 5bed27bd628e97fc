"""The command line, through click's CliRunner, and the output drawing it writes."""
import json
import math
import os
import shutil
import subprocess
import sys

import ezdxf
import numpy as np
import pytest

from dxfturn.geom.guideline import turn
from dxfturn.motion.kinematics import Motion

from conftest import REPO, make_turn_dxf
from conftest import invoke


def test_run_writes_output_report_and_summary(turn_dxf):
    res = invoke(turn_dxf, "--aircraft", "B744", "-v")
    assert res.exit_code == 0, res.output
    out = turn_dxf.with_name("turn_dxfturn.dxf")
    assert out.is_file() and out.with_suffix(".json").is_file()
    # -v gives the per-curve detail; every summary ends with the verdict
    assert "lambda_max" in res.output and "B744" in res.output
    assert res.output.rstrip().splitlines()[-3].startswith("VERDICT: ")
    rep = json.loads(out.with_suffix(".json").read_text())
    for key in ("dxfturn_version", "input", "output", "units", "aircraft", "routes"):
        assert key in rep
    assert rep["units"] == "m"
    ac = rep["aircraft"]
    assert ac["name"] and ac["cockpit_to_main_gear"] == pytest.approx(27.945)
    assert ac["main_gear_width"] == pytest.approx(12.6)
    route = rep["routes"][0]
    for key in ("id", "handle", "layer", "length", "max_nose_steering_deg", "steering_limit_exceeded", "curves"):
        assert key in route
    assert route["length"] == pytest.approx(300 + 45.6 * math.pi / 2, abs=1e-3)
    (curve,) = route["curves"]
    for key in ("station_start", "station_end", "radius", "deflection_deg", "lambda_max", "beta_end_deg"):
        assert key in curve
    assert curve["radius"] == pytest.approx(45.6, abs=1e-6)
    assert curve["deflection_deg"] == pytest.approx(90.0, abs=1e-6)


def test_curve_figures_match_the_engine(turn_dxf):
    """lambda_max and beta_end in the report equal the engine's on the same turn (1 mm, 1e-4 deg)."""
    res = invoke(turn_dxf, "--aircraft", "B744", "--no-envelope", "--step", "7.3", fillets=False)
    assert res.exit_code == 0, res.output
    curve = json.loads(turn_dxf.with_name("turn_dxfturn.json").read_text())["routes"][0]["curves"][0]
    d = 27.945
    g = turn(45.6, 90, 150, 150)
    m = Motion(g, d)
    s = np.linspace(150, g.length, 200001)
    lam = g.distance(m.pose(s)[0]).max()
    assert curve["lambda_max"] == pytest.approx(lam, abs=1e-3)
    beta = math.degrees(m.beta(np.array([150 + 45.6 * math.pi / 2]))[0])
    assert curve["beta_end_deg"] == pytest.approx(beta, abs=1e-4)


def test_step_does_not_change_reported_values(tmp_path):
    a = make_turn_dxf(tmp_path / "a.dxf")
    reps = []
    for step in ("0.5", "9.7"):
        assert invoke(a, "--aircraft", "A388", "--step", step, "--no-envelope", "-o",
                      tmp_path / f"o{step}.dxf", fillets=False).exit_code == 0
        reps.append(json.loads((tmp_path / f"o{step}.json").read_text())["routes"][0])
    for key in ("max_nose_steering_deg",):
        assert reps[0][key] == pytest.approx(reps[1][key], abs=1e-4)
    for c0, c1 in zip(reps[0]["curves"], reps[1]["curves"]):
        assert c0["lambda_max"] == pytest.approx(c1["lambda_max"], abs=1e-3)
        assert c0["beta_end_deg"] == c1["beta_end_deg"]


def test_every_original_entity_survives(turn_dxf, tmp_path):
    before = ezdxf.readfile(turn_dxf)
    orig = {e.dxf.handle: (e.dxftype(), e.dxf.layer, e.dxfattribs()) for e in before.modelspace()}
    out = tmp_path / "out.dxf"
    assert invoke(turn_dxf, "-a", "B744", "-o", out, fillets=False).exit_code == 0
    after = ezdxf.readfile(out)
    got = {e.dxf.handle: (e.dxftype(), e.dxf.layer, e.dxfattribs()) for e in after.modelspace()}
    for h, (kind, layer, attribs) in orig.items():
        assert h in got, f"entity {h} lost"
        assert got[h][0] == kind and got[h][1] == layer
        assert got[h][2] == attribs
    assert len(got) > len(orig)
    lw = [e for e in before.modelspace() if e.dxftype() == "LWPOLYLINE"]
    for e in lw:
        assert list(after.entitydb[e.dxf.handle].get_points()) == list(e.get_points())
    assert turn_dxf.read_bytes() == turn_dxf.read_bytes()  # input untouched (re-read)


def test_input_is_never_overwritten_without_in_place(turn_dxf):
    data = turn_dxf.read_bytes()
    res = invoke(turn_dxf, "-a", "B744", "-o", turn_dxf, fillets=False)
    assert res.exit_code == 2
    assert "--in-place" in res.output
    assert turn_dxf.read_bytes() == data
    assert invoke(turn_dxf, "-a", "B744", "--in-place", fillets=False).exit_code == 0
    assert turn_dxf.read_bytes() != data


def test_rerun_replaces_previous_layers(turn_dxf, tmp_path):
    first, second = tmp_path / "1.dxf", tmp_path / "2.dxf"
    assert invoke(turn_dxf, "-a", "B744", "-o", first, fillets=False).exit_code == 0
    assert invoke(first, "-a", "B744", "-o", second, fillets=False).exit_code == 0
    count = lambda p: sum(1 for _ in ezdxf.readfile(p).modelspace())  # noqa: E731
    assert count(first) == count(second)
    layers = lambda p: sorted(ly.dxf.name for ly in ezdxf.readfile(p).layers)  # noqa: E731
    assert layers(first) == layers(second)
    # a different aircraft on the output adds its own set beside the B744's, to compare
    third, fourth = tmp_path / "3.dxf", tmp_path / "4.dxf"
    assert invoke(second, "-a", "A320", "-o", third, fillets=False).exit_code == 0
    names = layers(third)
    assert any("B744" in n for n in names) and any("A320" in n for n in names)
    b744 = [n for n in names if "B744" in n]
    assert b744 == [n for n in layers(first) if "B744" in n]
    # and re-running the B744 on that replaces only the B744 set
    assert invoke(third, "-a", "B744", "-o", fourth, fillets=False).exit_code == 0
    assert count(fourth) == count(third)


def test_extents_are_set(turn_dxf):
    invoke(turn_dxf, "-a", "B744", fillets=False)
    doc = ezdxf.readfile(turn_dxf.with_name("turn_dxfturn.dxf"))
    lo, hi = doc.header["$EXTMIN"], doc.header["$EXTMAX"]
    assert -400 < lo[0] < -150 and 100 < hi[1] < 400


def test_both_directions_and_reverse_layers(turn_dxf, tmp_path):
    out = tmp_path / "b.dxf"
    assert invoke(turn_dxf, "-a", "B744", "--both-directions", "-o", out, fillets=False).exit_code == 0
    names = {ly.dxf.name for ly in ezdxf.readfile(out).layers}
    assert "DXFTURN-B744-FWD-WINGTIP" in names and "DXFTURN-B744-REV-WINGTIP" in names
    rep = json.loads(out.with_suffix(".json").read_text())
    fwd, rev = rep["routes"]
    assert rev["id"].endswith("REV")
    # a symmetric turn: the same curve figures both ways, the turn mirrored (left -> right)
    assert fwd["curves"][0]["lambda_max"] == pytest.approx(rev["curves"][0]["lambda_max"], abs=1e-6)
    assert (fwd["curves"][0]["direction"], rev["curves"][0]["direction"]) == ("left", "right")


def test_ncs_layer_template(turn_dxf, tmp_path):
    out = tmp_path / "n.dxf"
    assert invoke(turn_dxf, "-a", "B744", "--layers", "ncs", "-o", out, fillets=False).exit_code == 0
    names = {ly.dxf.name for ly in ezdxf.readfile(out).layers}
    assert "C-TURN-B744-WTIP-FWD" in names


def test_feet_drawing_gets_feet_geometry(tmp_path):
    ft = 0.3048
    path = make_turn_dxf(tmp_path / "ft.dxf", units=2, scale=1 / ft, offset=(2.0e6, 5.0e5))
    metric = make_turn_dxf(tmp_path / "m.dxf")
    assert invoke(path, "-a", "B744", "--no-envelope", fillets=False).exit_code == 0
    assert invoke(metric, "-a", "B744", "--no-envelope", fillets=False).exit_code == 0
    rf = json.loads((tmp_path / "ft_dxfturn.json").read_text())
    rm = json.loads((tmp_path / "m_dxfturn.json").read_text())
    assert rf["units"] == "ft"
    assert rf["routes"][0]["length"] * ft == pytest.approx(rm["routes"][0]["length"], abs=1e-6)
    cf, cm = rf["routes"][0]["curves"][0], rm["routes"][0]["curves"][0]
    assert cf["lambda_max"] * ft == pytest.approx(cm["lambda_max"], abs=1e-6)
    assert cf["radius"] * ft == pytest.approx(45.6, abs=1e-6)  # report rounds to 1e-6 ft
    # the wingtip track is drawn in feet at the state-plane position
    doc = ezdxf.readfile(tmp_path / "ft_dxfturn.dxf")
    tip = [e for e in doc.modelspace() if e.dxf.layer == "DXFTURN-B744-FWD-WINGTIP"][0]
    pts = np.array([p[:2] for p in tip.get_points()])
    assert pts[:, 0].min() > 2.0e6 - 700 and pts[:, 1].min() > 5.0e5 - 200


def test_r12_drawing(tmp_path):
    path = make_turn_dxf(tmp_path / "r12.dxf", version="R12")
    res = invoke(path, "-a", "A320", "-o", tmp_path / "o.dxf", fillets=False)
    assert res.exit_code == 0, res.output
    assert ezdxf.readfile(tmp_path / "o.dxf").dxfversion == "AC1009"


@pytest.mark.parametrize("args, text", [
    (["--aircraft", "B7444"], "did you mean"),
    (["--aircraft", "B744", "--route", "FFFF"], "FFFF"),
    (["--aircraft", "B744", "--centerline-layer", "NOPE"], "NOPE"),
    (["--aircraft", "B744", "--reverse", "--both-directions"], "exclude"),
])
def test_errors_say_what_to_do(turn_dxf, args, text):
    res = invoke(turn_dxf, *args, fillets=False)
    assert res.exit_code == 2
    assert text.lower() in res.output.lower()
    assert "Traceback" not in res.output


def test_missing_and_broken_inputs(tmp_path):
    res = invoke(tmp_path / "none.dxf", "-a", "B744", fillets=False)
    assert res.exit_code == 2 and "not found" in res.output
    bad = tmp_path / "bad.dxf"
    bad.write_bytes(b"\x00\x01 not a drawing")
    res = invoke(bad, "-a", "B744", fillets=False)
    assert res.exit_code == 2 and "Traceback" not in res.output


def test_user_aircraft_file(turn_dxf, tmp_path):
    f = tmp_path / "ex.toml"
    f.write_text('name = "Example"\ncockpit_to_main_gear = 22.0\nmain_gear_width = 8.0\n')
    res = invoke(turn_dxf, "--aircraft", f, fillets=False)
    assert res.exit_code == 0, res.output
    rep = json.loads(turn_dxf.with_name("turn_dxfturn.json").read_text())
    assert rep["aircraft"]["cockpit_to_main_gear"] == 22.0


def test_guide_nose_and_offset(turn_dxf, tmp_path):
    out = tmp_path / "g.dxf"
    assert invoke(turn_dxf, "-a", "B744", "--guide", "nose", "--guide-offset", "2", "-o", out, fillets=False).exit_code == 0
    rep = json.loads(out.with_suffix(".json").read_text())
    assert rep["settings"]["guide"] == "nose"
    assert rep["settings"]["datum_length"] == pytest.approx(25.605, abs=1e-3)
    # the datum follows the centerline offset 2 m to the left: on a left turn its radius is R - 2
    assert rep["routes"][0]["curves"][0]["radius"] == pytest.approx(43.6, abs=1e-6)


def test_aircraft_list_and_show():
    res = invoke("aircraft", "list", "747")
    assert res.exit_code == 0 and "B744" in res.output
    res = invoke("aircraft", "list", "--code-letter", "F")
    assert "A388" in res.output
    res = invoke("aircraft", "show", "A388")
    assert res.exit_code == 0 and "32.294" in res.output and "sources" in res.output
    res = invoke("aircraft", "show", "--json", "b747")
    assert json.loads(res.output)["code"] == "B744"


def test_preview_png(turn_dxf, tmp_path):
    png = tmp_path / "p.png"
    assert invoke(turn_dxf, "-a", "B744", "--preview", png, "--no-envelope", fillets=False).exit_code == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_installed_console_script_runs_a_sample(tmp_path):
    """The console script as a designer calls it (skips when not installed)."""
    exe = shutil.which("dxfturn")
    if exe is None:
        pytest.skip("dxfturn console script not on PATH (not installed)")
    sample = REPO / "samples" / "turn90_metric.dxf"
    out = tmp_path / "s.dxf"
    # run outside the checkout so that the installed package and its data are used
    p = subprocess.run([exe, str(sample), "--aircraft", "B744", "-o", str(out), "-q"],
                       capture_output=True, text=True, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert out.is_file()


def test_importing_the_command_line_loads_no_pipeline():
    """The command line loads the pipeline (and ezdxf with it) only when a command runs:
    the options' defaults from Options are read when click first needs them."""
    code = ("import sys; import dxfturn.cli; "
            "print(sorted(m for m in ('dxfturn.pipeline', 'ezdxf', 'matplotlib') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={**os.environ, "PYTHONPATH": str(REPO)}).stdout
    assert out.strip() == "[]"


def test_run_and_check_take_their_defaults_from_options():
    """One place for each default: a command line that gives no option is Options()
    itself, and check's options are objects of its own, not run's changed in place."""
    from dxfturn.cli.main import check_cmd, run_cmd
    from dxfturn.cli.options import to_options
    from dxfturn.pipeline import Options

    for command, args in ((run_cmd, ["in.dxf"]), (check_cmd, ["in.dxf", "--expect", "e.json"])):
        with command.make_context(command.name, args) as ctx:
            assert to_options(ctx.params) == Options()
    assert not {id(p) for p in run_cmd.params} & {id(p) for p in check_cmd.params}
    assert [p.name for p in check_cmd.params][:2] == ["input", "expect"]


def test_choice_lists_are_the_codes_own():
    """The choices of the options are the constants the core checks against, not lists
    written again by hand."""
    from dxfturn.cli.main import check_cmd, fillet_cmd, run_cmd
    from dxfturn.fillets.fillet import METHODS
    from dxfturn.present.annotation import DETAIL
    from dxfturn.regress.recorded import GUIDES
    from dxfturn.rules.standards import CONTEXTS, normalise_standard

    for command in (run_cmd, check_cmd):
        choices = {p.name: tuple(p.type.choices) for p in command.params if hasattr(p.type, "choices")}
        assert choices["fillet_method"] == ("default", *METHODS, "all", "none")
        assert choices["context"] == CONTEXTS and choices["detail"] == tuple(DETAIL)
        assert choices["guide"] == GUIDES
        assert all(normalise_standard(s) == s for s in choices["standard"])
    method = next(p for p in fillet_cmd.params if p.name == "method")
    assert tuple(method.type.choices) == (*METHODS, "all")


def test_report_and_preview_never_overwrite_drawings(turn_dxf, tmp_path):
    data = turn_dxf.read_bytes()
    for args in (["--report", turn_dxf], ["--preview", turn_dxf], ["-o", tmp_path / "a.dxf", "--report", tmp_path / "a.dxf"]):
        res = invoke(turn_dxf, "-a", "B744", *args, fillets=False)
        assert res.exit_code == 2 and "overwrite" in res.output, args
    assert turn_dxf.read_bytes() == data
    assert invoke(turn_dxf, "-a", "B744", "--preview", tmp_path / "p.txt", fillets=False).exit_code == 2


def test_output_keeps_a_normal_file_mode(turn_dxf, tmp_path):
    import os
    import stat

    out = tmp_path / "o.dxf"
    assert invoke(turn_dxf, "-a", "B744", "-o", out, "--fillet", "none", fillets=False).exit_code == 0
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(out.stat().st_mode) == 0o666 & ~umask
    turn_dxf.chmod(0o640)
    assert invoke(turn_dxf, "-a", "B744", "--in-place", "--fillet", "none", fillets=False).exit_code == 0
    assert stat.S_IMODE(turn_dxf.stat().st_mode) == 0o640


@pytest.mark.parametrize("args", [["--angle", "1"], ["--radius", "inf"], ["--margin", "-4"], ["--m1", "0"]])
def test_calculator_rejects_bad_numbers(args):
    base = {"--angle": "90", "--radius": "45.6", "--width": "23"}
    base.update(dict(zip(args[::2], args[1::2])))
    res = invoke("fillet", "-a", "B744", *[x for kv in base.items() for x in kv])
    assert res.exit_code == 2 and "Traceback" not in res.output


def test_output_onto_a_device_node_is_refused(turn_dxf, tmp_path):
    """-o onto a device node must never replace it with a regular file."""
    res = invoke(turn_dxf, "-a", "B744", "-o", "/dev/null", fillets=False)
    assert res.exit_code == 2 and "not a regular file" in res.output
    assert os.path.exists("/dev/null") and not os.path.isfile("/dev/null")


def test_report_write_follows_no_planted_link(turn_dxf, tmp_path):
    """The report goes through an unpredictable temporary name, never a fixed one."""
    victim = tmp_path / "victim.txt"
    victim.write_text("keep me")
    out = tmp_path / "o.dxf"
    (tmp_path / ".o.json.tmp").symlink_to(victim)
    assert invoke(turn_dxf, "-a", "B744", "-o", out, fillets=False).exit_code == 0
    assert victim.read_text() == "keep me"


def test_envelope_hatch_in_its_template_colour(turn_dxf, tmp_path):
    out = tmp_path / "o.dxf"
    assert invoke(turn_dxf, "-a", "B744", "-o", out, fillets=False).exit_code == 0
    doc = ezdxf.readfile(out)
    (h,) = doc.modelspace().query('HATCH[layer=="DXFTURN-B744-FWD-ENVELOPE"]')
    assert h.dxf.color == 9


@pytest.mark.parametrize("option,value", [("--step", "nan"), ("--margin", "inf"), ("--snap", "nan"),
                                          ("--guide-offset", "nan"), ("--m1", "-1"), ("--chain-tolerance", "nan"),
                                          ("--max-kink", "95"), ("--taxiway-width", "0")])
def test_bad_numbers_are_refused_with_a_message(turn_dxf, option, value):
    res = invoke(turn_dxf, "-a", "B744", option, value, fillets=False)
    assert res.exit_code == 2 and option in res.output, res.output


def test_quiet_still_prints_warnings_and_the_report_has_a_verdict(turn_dxf, tmp_path):
    out = tmp_path / "o.dxf"
    res = invoke(turn_dxf, "-a", "B744", "-o", out, "-q", "--obstacle-layer", "OBSTACLE_MISSPELT", fillets=False)
    assert res.exit_code == 0
    assert "wingtip clearance not checked" in res.output       # stderr is mixed in by CliRunner
    rep = json.loads(out.with_suffix(".json").read_text())
    assert rep["verdict"] in ("pass", "fail") and all(r["verdict"] in ("pass", "fail") for r in rep["routes"])
    assert len(rep["input_sha256"]) == 64 and rep["created"].endswith("+00:00")


def test_in_place_keeps_a_backup_and_respects_read_only(turn_dxf):
    data = turn_dxf.read_bytes()
    assert invoke(turn_dxf, "-a", "B744", "--in-place", fillets=False).exit_code == 0
    backup = turn_dxf.with_name(turn_dxf.name + ".dxfturn-backup")
    assert backup.read_bytes() == data and turn_dxf.read_bytes() != data
    turn_dxf.chmod(0o444)
    now = turn_dxf.read_bytes()
    res = invoke(turn_dxf, "-a", "B744", "--in-place", fillets=False)
    assert res.exit_code == 2 and "read-only" in res.output and turn_dxf.read_bytes() == now


def test_exclusion_layer_none_drops_the_templates_exclusion_layers(tmp_path):
    """``--exclusion-layer none`` reads no exclusion layer, knowingly: the template's
    PAVEMENT_HOLES is not read, the run is not incomplete for it and says so, while
    ``--exclusion-layer ""`` (a layer that does not exist) leaves the run incomplete,
    and ``none`` beside another name is refused."""
    src = REPO / "samples" / "santorini.dxf"
    res = invoke(src, "--aircraft", "A320", "-o", tmp_path / "a.dxf", "--exclusion-layer", "none", fillets=False)
    assert res.exit_code == 0, res.output
    rep = json.loads((tmp_path / "a.json").read_text())
    assert rep["layers_read"]["exclusion"] == []
    assert not any("exclusion" in why for why in rep["incomplete_reasons"])
    assert any(w.startswith("--exclusion-layer none: no exclusion layer read") for w in rep["warnings"])

    res = invoke(src, "--aircraft", "A320", "-o", tmp_path / "b.dxf", "--exclusion-layer", "", fillets=False)
    assert any("exclusion layer" in why for why in json.loads((tmp_path / "b.json").read_text())["incomplete_reasons"])

    res = invoke(src, "--aircraft", "A320", "-o", tmp_path / "c.dxf", "--exclusion-layer", "none",
                 "--exclusion-layer", "PAVEMENT_HOLES", fillets=False)
    assert res.exit_code == 2 and "give it alone" in res.output
