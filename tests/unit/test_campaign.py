"""Campaign mechanics: order, failure isolation, exit codes (issue 8 'Behaviour')."""

from pathlib import Path

from pedcert.loadcase.campaign import CaseJob, CaseOutcome, exit_code, run_cases, summary_rows


def fake_runner(job: CaseJob) -> CaseOutcome:
    """Module-level so it pickles into worker processes."""
    if job.case == "MPV40":
        raise FloatingPointError("planted failure")
    if job.case == "RDS30":
        return CaseOutcome(job.case, "no_head_impact", "no head contact before 213.1 ms")
    return CaseOutcome(job.case, "ok", c_ms=1.0, h_ms=100.0, hit_ms=100.0)


JOBS = [CaseJob(c, Path("unused")) for c in ("FCR30", "MPV40", "RDS30", "SUV50")]


def test_failures_are_isolated_in_process():
    out = run_cases(JOBS, fake_runner, workers=1)
    assert [o.case for o in out] == ["FCR30", "MPV40", "RDS30", "SUV50"]
    assert [o.status for o in out] == ["ok", "error", "no_head_impact", "ok"]
    assert "planted failure" in out[1].message
    assert exit_code(out) == 3
    assert exit_code([out[0], out[3]]) == 0


def test_failures_are_isolated_across_processes():
    done = []
    out = run_cases(JOBS, fake_runner, workers=2, on_done=lambda o: done.append(o.case))
    assert [o.status for o in out] == ["ok", "error", "no_head_impact", "ok"]
    assert sorted(done) == sorted(j.case for j in JOBS)


def test_summary_rows_format_missing_values():
    rows = summary_rows([CaseOutcome("FCR30", "error", "x")])
    assert rows[0][:3] == ["FCR30", "error", "-"]
