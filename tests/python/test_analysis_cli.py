"""The analysis subcommands of the command line: ``lyapunov``, ``poincare``, ``spectrum``,
``sync``: help, output, figures, and exit status 2 for bad input."""

from __future__ import annotations

import pytest

from stickslip.cli import main

COMMANDS = ("lyapunov", "poincare", "spectrum", "sync")


@pytest.mark.parametrize("command", COMMANDS)
def test_help(capsys, command):
    assert main([command, "--help"]) == 0
    assert "SCENE_OR_FILE" in capsys.readouterr().out


def test_lyapunov(capsys, tmp_path):
    plot = tmp_path / "ly.png"
    assert (
        main(
            ["lyapunov", "fig13", "--t-end", "12", "--t-start", "2", "-n", "2", "--plot", str(plot)]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "lambda_1" in out and "lambda_2" in out and plot.exists()


def test_poincare_with_orbit(capsys, tmp_path):
    data = tmp_path / "sec.npz"
    argv = ["poincare", "fig05", "--set", "v_dr=0.1", "--t-end", "55", "--t-start", "50"]
    assert main([*argv, "--orbit", "--save", str(data)]) == 0
    out = capsys.readouterr().out
    assert "periodic orbit: period 0.94258" in out and "stable" in out and data.exists()


def test_spectrum_and_sync(capsys):
    assert main(["spectrum", "fig13", "--t-end", "40", "-q", "x1", "--peaks", "2"]) == 0
    out = capsys.readouterr().out
    assert out.count("peak ") == 2
    assert main(["sync", "fig13", "--t-end", "60"]) == 0
    out = capsys.readouterr().out
    assert "in phase" in out and "phase-locking index" in out and "beat period" in out


@pytest.mark.parametrize(
    "argv",
    [
        ["lyapunov", "fig13", "-n", "0", "--t-end", "5"],
        ["lyapunov", "no-such-scene"],
        ["lyapunov", "fig13", "--t-start", "500"],
        ["poincare", "fig13", "--section", "phi1:sideways"],
        ["poincare", "fig13", "-x", "nope"],
        ["spectrum", "fig13", "-q", "nope"],
        ["sync", "fig13", "--set", "nokey=1"],
        ["sync", "fig13", "--rtol", "-1"],
    ],
)
def test_bad_input_exits_2(capsys, argv):
    assert main(argv) == 2
    assert "stickslip: error:" in capsys.readouterr().err
