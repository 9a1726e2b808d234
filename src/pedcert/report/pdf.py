"""The PDF dossier: the dossier's own XHTML laid out by WeasyPrint (optional extra ``pedcert[pdf]``).

One document, two media: the browser shows dossier.html, WeasyPrint prints the same markup with the
template's ``@media print`` / ``@page`` rules (A4, page numbers, rows and figures kept whole).
"""

from __future__ import annotations

from pathlib import Path

PDF_EXTRA = "pip install 'pedcert[pdf]'"
#: Debian packages WeasyPrint loads at import (pango and its font stack); README "The dossier".
SYSTEM_LIBS = "libpango-1.0-0 libpangoft2-1.0-0 libharfbuzz0b fonts-dejavu-core"


class PdfUnavailable(ValueError):
    """WeasyPrint (or the pango libraries it loads) is missing; the message says what to install."""


def _weasyprint():
    try:
        import weasyprint
    except ImportError:
        raise PdfUnavailable(
            f"the PDF dossier needs WeasyPrint, which is not installed: {PDF_EXTRA} (or drop --pdf)"
        ) from None
    except OSError as exc:  # pango/gobject not found by cffi's dlopen
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise PdfUnavailable(
            f"the PDF dossier needs WeasyPrint's system libraries ({first}): on Debian "
            f"apt-get install {SYSTEM_LIBS} (or drop --pdf)"
        ) from None
    return weasyprint


def require_pdf() -> None:
    """Raise PdfUnavailable now, before any work, when a PDF cannot be written."""
    _weasyprint()


def write_pdf(html: str, path: Path, base_url: str | None = None) -> Path:
    """Lay out ``html`` (the dossier XHTML) for print and write it to ``path``."""
    weasyprint = _weasyprint()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    weasyprint.HTML(string=html, base_url=base_url or str(path.parent), media_type="print").write_pdf(path)
    return path
