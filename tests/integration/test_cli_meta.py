"""Meta-tests over every subcommand: --help works, every leaf command offers --json, and a
missing input file is bad input (exit 2, one line, no traceback)."""

import typer.main
from typer.testing import CliRunner

from cli.main import app

runner = CliRunner()


def _leaves(group, prefix=()):
    for name, cmd in group.commands.items():
        if hasattr(cmd, "commands"):
            yield from _leaves(cmd, prefix + (name,))
        else:
            yield prefix + (name,), cmd


def test_every_command_has_help_and_json():
    root = typer.main.get_command(app)
    leaves = list(_leaves(root))
    assert len(leaves) >= 5
    for path, cmd in leaves:
        r = runner.invoke(app, [*path, "--help"])
        assert r.exit_code == 0, (path, r.output)
        opts = {o for p in cmd.params for o in getattr(p, "opts", [])}
        assert "--json" in opts, f"{' '.join(path)} has no --json"


def test_missing_file_is_exit_2_for_file_commands(tmp_path):
    root = typer.main.get_command(app)
    missing = str(tmp_path / "missing.h5")
    checked = 0
    for path, cmd in _leaves(root):
        args = [p for p in cmd.params if p.param_type_name == "argument"]
        if not args or not all(a.required for a in args):
            continue
        argv = [*path]
        argv += [missing] * len(args)
        for o in cmd.params:
            if o.param_type_name == "option" and o.required:
                argv += [o.opts[0], str(tmp_path / f"out_{checked}.h5")]
        r = runner.invoke(app, argv)
        assert r.exit_code == 2, (path, r.output)
        lines = [ln for ln in r.output.splitlines() if ln.strip()]
        assert "Traceback" not in r.output and len(lines) == 1, (path, r.output)
        checked += 1
    assert checked >= 3


def test_a_negative_seed_is_exit_2_for_every_command_with_seed(tmp_path):
    # numpy's generators refuse seeds < 0; `rig simulate --seed -3` once ended in its traceback
    root = typer.main.get_command(app)
    checked = 0
    for path, cmd in _leaves(root):
        if "--seed" not in {o for p in cmd.params for o in getattr(p, "opts", [])}:
            continue
        args = [p for p in cmd.params if p.param_type_name == "argument"]
        config = tmp_path / "config.yaml"
        config.write_text("seed: 1\n")
        argv = [*path, *([str(config)] * len(args)), "--seed", "-3", "-o", str(tmp_path / "out.h5")]
        r = runner.invoke(app, argv)
        lines = [ln for ln in r.output.splitlines() if ln.strip()]
        assert r.exit_code == 2 and len(lines) == 1 and "--seed" in lines[0], (path, r.output)
        assert not (tmp_path / "out.h5").exists()
        checked += 1
    assert checked >= 2
