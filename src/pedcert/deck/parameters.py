"""*PARAMETER and *PARAMETER_EXPRESSION: named values substituted as ``&name`` / ``-&name``.

The first letter of a parameter field gives its type: ``R`` real, ``I`` integer, ``C``
character. Names are case-insensitive. A parameter must be defined before it is used (the
reader works top to bottom, includes in place). Expressions allow numbers, other
parameters, ``+ - * / **``, parentheses, ``pi`` and the functions below; nothing else is
evaluated.

Limits (a deck is untrusted input): arithmetic is in double precision, as the solver's, so
``9**9**9`` overflows at once instead of building a Python integer of 370 million digits; a value
beyond ``MAX_MAGNITUDE`` in magnitude (intermediate or final), a non-finite one, and an expression of
more than ``MAX_OPERATIONS`` operations are refused with the file and line.
"""

from __future__ import annotations

import ast
import math

from pedcert.deck.fields import FieldError, parse_int, parse_real

#: pedcert's bound on any value in an expression: far above any physical quantity in mm-ms-kg and
#: the 1e20-1e28 "infinite" flags of LS-DYNA inputs, far below the float64 overflow.
MAX_MAGNITUDE = 1e100
#: At most this many operators, calls and operands in one expression (a card holds 70 characters).
MAX_OPERATIONS = 500
_INT64 = 2**63

_FUNCS = {
    "sin": math.sin,
    "cos": math.cos,
    "tan": math.tan,
    "asin": math.asin,
    "acos": math.acos,
    "atan": math.atan,
    "atan2": math.atan2,
    "sqrt": math.sqrt,
    "exp": math.exp,
    "log": math.log,
    "log10": math.log10,
    "abs": abs,
    "min": min,
    "max": max,
    "int": int,
    "aint": math.trunc,
}
_BIN = {
    ast.Add: lambda a, b: a + b,
    ast.Sub: lambda a, b: a - b,
    ast.Mult: lambda a, b: a * b,
    ast.Div: lambda a, b: a / b,
    ast.Pow: lambda a, b: a**b,
}


class Parameters:
    def __init__(self) -> None:
        self.values: dict[str, tuple[str, object]] = {}

    def define(self, field_text: str, value_text: str) -> None:
        s = field_text.strip()
        if not s:
            if value_text.strip():
                raise FieldError("parameter value without a name")
            return
        typ, name = s[0].upper(), s[1:].strip().upper()
        if typ not in "RIC" or not name:
            raise FieldError(f"parameter field {s!r} must be 'R name', 'I name' or 'C name'")
        if typ == "R":
            val: object = parse_real(self.resolve_text(value_text, "f"))
        elif typ == "I":
            val = parse_int(self.resolve_text(value_text, "i"))
        else:
            val = value_text.strip()
        self.values[name] = (typ, val)

    def define_expression(self, field_text: str, expression: str) -> None:
        s = field_text.strip()
        typ, name = s[:1].upper(), s[1:].strip().upper()
        if typ not in "RI" or not name:
            raise FieldError(f"parameter field {s!r} must be 'R name' or 'I name'")
        v = self.evaluate(expression)
        if typ == "I":
            if not -_INT64 < v < _INT64:
                raise FieldError(f"{expression.strip()!r} = {v:g} is not an integer in range for I {name}")
            self.values[name] = (typ, int(v))
        else:
            self.values[name] = (typ, float(v))

    def lookup(self, token: str):
        """``&name`` or ``-&name`` -> value."""
        neg = token.startswith("-")
        name = token.lstrip("-")[1:].strip().upper()
        if name not in self.values:
            raise FieldError(f"parameter &{name} is not defined (define it with *PARAMETER before use)")
        typ, val = self.values[name]
        if neg:
            if typ == "C":
                raise FieldError(f"cannot negate character parameter &{name}")
            val = -val  # type: ignore[operator]
        return val

    def resolve_text(self, text: str, typ: str) -> str:
        s = text.strip()
        if s.startswith("&") or s.startswith("-&"):
            return repr(self.lookup(s))
        return text

    def evaluate(self, expression: str) -> float:
        text = expression.strip()
        if len(text) > 20 * MAX_OPERATIONS:
            raise FieldError(
                f"expression of {len(text)} characters has more than {MAX_OPERATIONS} operations"
            )
        try:
            tree = ast.parse(text.replace("&", ""), mode="eval")
        except (SyntaxError, RecursionError, MemoryError):
            raise FieldError(f"cannot parse expression {text[:80]!r}") from None
        if sum(1 for _ in ast.walk(tree)) > 2 * MAX_OPERATIONS:
            raise FieldError(f"expression {text[:40]!r}... has more than {MAX_OPERATIONS} operations")

        def bounded(v):
            if not math.isfinite(v) or abs(v) > MAX_MAGNITUDE:
                raise FieldError(
                    f"cannot evaluate {text[:80]!r}: a value beyond the limit {MAX_MAGNITUDE:g} in magnitude"
                )
            return v

        def ev(n):
            if isinstance(n, ast.Expression):
                return ev(n.body)
            if (
                isinstance(n, ast.Constant)
                and isinstance(n.value, int | float)
                and not isinstance(n.value, bool)
            ):
                return bounded(float(n.value)) if abs(n.value) <= MAX_MAGNITUDE else bounded(math.inf)
            if isinstance(n, ast.BinOp) and type(n.op) in _BIN:
                a, b = ev(n.left), ev(n.right)
                try:
                    return bounded(_BIN[type(n.op)](a, b))
                except OverflowError:
                    return bounded(math.inf)
            if isinstance(n, ast.UnaryOp) and isinstance(n.op, ast.USub | ast.UAdd):
                v = ev(n.operand)
                return -v if isinstance(n.op, ast.USub) else v
            if isinstance(n, ast.Name):
                key = n.id.upper()
                if key == "PI":
                    return math.pi
                if key in self.values and self.values[key][0] in "RI":
                    return self.values[key][1]
                raise FieldError(f"unknown name {n.id!r} in expression")
            if isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and n.func.id.lower() in _FUNCS:
                try:
                    return bounded(float(_FUNCS[n.func.id.lower()](*[ev(a) for a in n.args])))
                except OverflowError:
                    return bounded(math.inf)
            raise FieldError(f"unsupported construct in expression {text[:80]!r}")

        try:
            return ev(tree)
        except (ArithmeticError, ValueError, TypeError) as e:
            if isinstance(e, FieldError):
                raise
            raise FieldError(f"cannot evaluate {text[:80]!r}: {e}") from None
