"""One self-contained HTML page: sections of text, sortable tables and interactive plotly figures, with
plotly's JavaScript inlined once, so the file opens offline by double-click (no CDN, no server)."""

from __future__ import annotations

import html

#: Sorts a table by a clicked header: numbers as numbers, text as text; a second click reverses.
_SORT_JS = """
function axislabSort(th) {
  const table = th.closest('table'), body = table.tBodies[0], i = th.cellIndex;
  const up = th.dataset.dir !== 'up'; th.dataset.dir = up ? 'up' : 'down';
  const key = r => { const t = r.cells[i].dataset.v ?? r.cells[i].textContent.trim();
                     const x = parseFloat(t); return isNaN(x) ? t : x; };
  const rows = Array.from(body.rows).sort((a, b) => {
    const x = key(a), y = key(b);
    const c = (typeof x === typeof y) ? (x < y ? -1 : x > y ? 1 : 0) : (typeof x === 'number' ? -1 : 1);
    return up ? c : -c; });
  rows.forEach(r => body.appendChild(r));
}
"""

_STYLE = """
body { font-family: system-ui, sans-serif; margin: 1.5em auto; max-width: 1400px; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.25em; margin-top: 2em; border-bottom: 1px solid #ccc; }
h3 { font-size: 1.05em; }
table.axislab { border-collapse: collapse; font-size: 0.85em; margin: 0.5em 0 1em; }
table.axislab th { cursor: pointer; background: #f0f0f0; position: sticky; top: 0; }
table.axislab th, table.axislab td { border: 1px solid #ddd; padding: 2px 6px; text-align: right; }
table.axislab td:first-child, table.axislab th:first-child { text-align: left; }
p.note { color: #555; font-size: 0.9em; } pre { background: #f7f7f7; padding: 0.5em; overflow-x: auto; }
div.figure { margin: 0.5em 0 1.5em; }
"""


def counter(progress, total):
    """A function ``drawn(label)`` that counts the figures drawn and reports each as
    ``progress(done, total, "drawing LABEL")``; it does nothing when ``progress`` is None.

    Examples
    --------
    >>> seen = []
    >>> drawn = counter(lambda i, n, label: seen.append((i, n, label)), 2)
    >>> drawn("a"); drawn("b"); seen
    [(1, 2, 'drawing a'), (2, 2, 'drawing b')]
    """
    done = 0

    def drawn(label):
        nonlocal done
        done += 1
        if progress:
            progress(done, total, f"drawing {label}")

    return drawn


class Page:
    """An HTML page built section by section; :meth:`html` returns the whole file's text."""

    def __init__(self, title, subtitle=""):
        self.title, self.subtitle, self.parts, self.figures = title, subtitle, [], 0

    def heading(self, text, level=2):
        """A heading of ``level`` (2: a section, 3: a subsection)."""
        self.parts.append(f"<h{level}>{html.escape(text)}</h{level}>")

    def text(self, text, cls=None):
        """A paragraph (``cls="note"``: a side note)."""
        c = f' class="{cls}"' if cls else ""
        self.parts.append(f"<p{c}>{html.escape(text)}</p>")

    def pre(self, text):
        """Preformatted text (a table as the CLI prints it)."""
        self.parts.append(f"<pre>{html.escape(text)}</pre>")

    def table(self, columns, rows):
        """A table sortable by its headers: ``columns`` the header texts, ``rows`` lists of cells (a
        number sorts as a number and is shown with up to 6 significant digits; None is blank)."""
        head = "".join(f'<th onclick="axislabSort(this)">{html.escape(c)}</th>' for c in columns)
        body = []
        for row in rows:
            cells = []
            for v in row:
                if v is None or (isinstance(v, float) and v != v):
                    cells.append("<td></td>")
                elif isinstance(v, (int, float)) and not isinstance(v, bool):
                    cells.append(f'<td data-v="{float(v)!r}">{v:.6g}</td>')
                else:
                    cells.append(f"<td>{html.escape(str(v))}</td>")
            body.append("<tr>" + "".join(cells) + "</tr>")
        self.parts.append(f'<table class="axislab"><thead><tr>{head}</tr></thead><tbody>{"".join(body)}</tbody>'
                          "</table>")

    def figure(self, fig, height=None):
        """A plotly figure, drawn from its JSON (numbers as plotly's binary arrays) by the page's one copy
        of plotly.js."""
        self.figures += 1
        div = f"axislab-fig-{self.figures}"
        if height:
            fig.update_layout(height=height)
        spec = fig.to_json().replace("</", "<\\/")     # no "</script>" inside the script
        self.parts.append(f'<div class="figure" id="{div}" data-axislab-figure="1"></div>'
                          f'<script>(function(){{const f={spec};Plotly.newPlot("{div}",f.data,f.layout,'
                          f'{{"responsive":true,"displaylogo":false}});}})();</script>')

    def html(self):
        """The whole page: plotly.js and the sorting script inlined in the head, then the sections."""
        from plotly.offline import get_plotlyjs

        sub = f"<p class=\"note\">{html.escape(self.subtitle)}</p>" if self.subtitle else ""
        return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                f"<title>{html.escape(self.title)}</title><style>{_STYLE}</style>"
                f"<script>{get_plotlyjs()}</script><script>{_SORT_JS}</script></head><body>"
                f"<h1>{html.escape(self.title)}</h1>{sub}" + "\n".join(self.parts) + "</body></html>\n")
