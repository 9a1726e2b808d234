"""Which pedestrian models a corridor set was built from, and the warnings that follow (issue 18).

A corridor set built from a model's own variants cannot certify that model: the model is compared
with itself. Every result set of ``pedcert run`` (and of ``pedcert study``) records the sha256 of
its pedestrian deck in the root attribute ``deck_sha256`` of ``results.h5``
(:func:`pedcert.loadcase.pipeline.execute_run`; the run report prints it under "pedestrian
deck"); a demonstration set keeps that hash for every source, and ``pedcert check`` compares it
with the checked result set's.
"""

from __future__ import annotations

from pedcert.results.case import ResultSet
from pedcert.rules.corridors import CorridorSet

#: The ``results.h5`` root attribute (ResultSet.meta key) holding the pedestrian deck's sha256.
PEDESTRIAN_SHA256_KEY = "deck_sha256"


def pedestrian_sha256(results: ResultSet | dict) -> str | None:
    """The pedestrian deck's sha256 a result set records, or None (CSV, ISO-MME, LS-DYNA output)."""
    meta = results.meta if isinstance(results, ResultSet) else results
    sha = str(meta.get(PEDESTRIAN_SHA256_KEY, "") or "").strip().lower()
    return sha if len(sha) == 64 and all(c in "0123456789abcdef" for c in sha) else None


def source_models(sets: list[tuple[str, ResultSet]]) -> list[dict]:
    """{label, pedestrian_sha256} of every source result set (None where it records none)."""
    return [{"label": lab, "pedestrian_sha256": pedestrian_sha256(rs)} for lab, rs in sets]


def missing_hash_notes(models: list[dict]) -> list[str]:
    return [
        f"{m['label']}: the result set records no pedestrian deck sha256 ({PEDESTRIAN_SHA256_KEY}); "
        "source_models holds null for it, and a check cannot tell whether it is the checked model"
        for m in models
        if m["pedestrian_sha256"] is None
    ]


def duplicate_warnings(models: list[dict]) -> list[str]:
    """One line per pedestrian sha256 recorded by two or more sources."""
    by_sha: dict[str, list[str]] = {}
    for m in models:
        if m["pedestrian_sha256"] is not None:
            by_sha.setdefault(m["pedestrian_sha256"], []).append(m["label"])
    return [
        f"sources {', '.join(labels)} record the same pedestrian deck (sha256 {sha}): duplicate members "
        "unless they differ in other inputs (vehicle, friction, settings)"
        for sha, labels in by_sha.items()
        if len(labels) > 1
    ]


def source_warning(cset: CorridorSet | None, results: ResultSet | dict) -> str | None:
    """The warning of ``pedcert check`` when the checked model is one of the set's sources."""
    if cset is None:
        return None
    labels = cset.sources_with(pedestrian_sha256(results))
    if not labels:
        return None
    return (
        f"the checked model is one of the sources of corridor set {cset.name} ({', '.join(labels)}): "
        "its corridors cannot certify it"
    )


def mark_demonstration(
    cs: CorridorSet, sets: list[tuple[str, ResultSet]], *, ensemble: str, command: str, commit: str
) -> list[str]:
    """Mark ``cs`` a demonstration set built from ``sets``; returns the lines for the build report."""
    if cs.official:
        raise ValueError(
            "a corridor set cannot be both official and demonstration (--official, --demonstration)"
        )
    models = source_models(sets)
    cs.demonstration = True
    cs.source_models = models
    cs.meta.update(ensemble=ensemble, command=command, commit=commit)
    hashes = sorted({m["pedestrian_sha256"] for m in models if m["pedestrian_sha256"]})
    lines = [
        "demonstration set (not official): a pass against it is not a certification",
        f"  ensemble: {ensemble}",
        f"  command: {command}",
        f"  commit: {commit}",
    ]
    if hashes:
        lines.append(
            f"a model among the sources cannot be certified by this set: pedcert check warns when the "
            f"checked result set records one of these pedestrian deck sha256: {', '.join(hashes)}"
        )
    return lines + missing_hash_notes(models)
