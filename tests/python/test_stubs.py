"""The hand-written type stubs (ibl/_ibl.pyi) against the built module, which is the truth: the
same names both ways, and for every function and method the signature pybind11 reports
(parameter names, order and kinds, which have defaults, and the defaults' values where the stubs
spell them out). Types are not compared: pybind11 spells them its own way (ibl._ibl.Image,
numpy.ndarray[numpy.float32], Union[...]) where the stubs use aliases."""

import ast
import dataclasses
import pathlib
import re

import ibl
from ibl import _ibl

STUBS = pathlib.Path(_ibl.__file__).with_name("_ibl.pyi")

# Names the stubs declare with no pybind11 counterpart: the buffer protocol is a C slot (Python
# names it __buffer__ only from 3.12, PEP 688); the stubs declare it so numpy.asarray(image) types.
STUB_ONLY = {("Image", "__buffer__")}


# --- the stubs ---------------------------------------------------------------------------------


@dataclasses.dataclass
class Scope:
    """What a module or class body declares."""

    functions: dict = dataclasses.field(default_factory=dict)  # name -> [FunctionDef, one per overload]
    attributes: dict = dataclasses.field(default_factory=dict)  # name -> writable
    values: dict = dataclasses.field(default_factory=dict)  # name -> expression (aliases, enum members)
    classes: dict = dataclasses.field(default_factory=dict)  # name -> ClassDef


def _decorators(node: ast.FunctionDef) -> set:
    return {ast.unparse(d) for d in node.decorator_list}


def _scope(body: list) -> Scope:
    scope = Scope()
    for node in body:
        if isinstance(node, ast.FunctionDef):
            decorators = _decorators(node)
            if "property" in decorators:
                scope.attributes.setdefault(node.name, False)
            elif f"{node.name}.setter" in decorators:
                scope.attributes[node.name] = True
            else:
                scope.functions.setdefault(node.name, []).append(node)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            scope.attributes[node.target.id] = True
        elif isinstance(node, ast.Assign):
            scope.values.update((t.id, node.value) for t in node.targets if isinstance(t, ast.Name))
        elif isinstance(node, ast.ClassDef):
            scope.classes[node.name] = node
    return scope


def _stubs() -> Scope:
    return _scope(ast.parse(STUBS.read_text()).body)


def _base_names(node: ast.ClassDef) -> list:
    """class MeshList(_List[Mesh]) -> ["_List"]; class Error(RuntimeError) -> ["RuntimeError"]."""
    return [ast.unparse(b.value if isinstance(b, ast.Subscript) else b) for b in node.bases]


def _class_scope(stubs: Scope, name: str) -> Scope:
    """A stub class's declarations with those it inherits from other stub classes (_List's)."""
    node = stubs.classes[name]
    scope = Scope()
    for base in _base_names(node):
        if base in stubs.classes:
            inherited = _class_scope(stubs, base)
            for field in dataclasses.fields(Scope):
                getattr(scope, field.name).update(getattr(inherited, field.name))
    own = _scope(node.body)
    for field in dataclasses.fields(Scope):
        getattr(scope, field.name).update(getattr(own, field.name))
    return scope


# --- the module --------------------------------------------------------------------------------


def _is_pybind11_enum(cls: type) -> bool:
    return "__entries" in vars(cls)


def _module_class(cls: type) -> Scope:
    """A class's own functions (name -> (function, static)), properties (name -> writable) and,
    for an enum, members (name -> int). py::enum_'s machinery (name, value, __int__, ...) is left
    out: the stubs declare enums as enum.Enum, whose typing covers it."""
    scope = Scope()
    enum = _is_pybind11_enum(cls)
    for name, value in vars(cls).items():
        if name.startswith("_") and not (name.startswith("__") and name.endswith("__")):
            continue
        if enum:
            if isinstance(value, cls):
                scope.values[name] = int(value)
        elif isinstance(value, property):
            scope.attributes[name] = value.fset is not None
        elif isinstance(value, staticmethod):
            scope.functions[name] = (value.__func__, True)
        elif type(value).__name__ == "instancemethod":  # a pybind11 method; slot wrappers are not
            scope.functions[name] = (value, False)
    return scope


def _module_names() -> dict:
    return {name: value for name, value in vars(_ibl).items()
            if not (name.startswith("__") and name != "__version__")}


# --- signatures --------------------------------------------------------------------------------


def _top_level(text: str, separator: str) -> list:
    """Splits at the separators outside brackets and quoted strings."""
    parts, depth, quote, start, i = [], 0, None, 0, 0
    while i < len(text):
        c = text[i]
        if quote:
            if c == "\\":
                i += 1
            elif c == quote:
                quote = None
        elif depth == 0 and text.startswith(separator, i):
            parts.append(text[start:i])
            start = i = i + len(separator)
            continue
        elif c in "'\"":
            quote = c
        elif c in "([{":
            depth += 1
        elif c in ")]}":
            depth -= 1
        i += 1
    parts.append(text[start:])
    return parts


@dataclasses.dataclass
class Parameter:
    kind: str  # "positional", "positional-only", "keyword-only", "*args", "**kwargs"
    name: str
    default: object = None  # the module's repr of it, or the stub's expression; None when it has none

    def token(self) -> str:
        prefix = {"*args": "*", "**kwargs": "**"}.get(self.kind, "")
        return prefix + self.name + ("=..." if self.default is not None else "")


def _module_signatures(function, name: str) -> list:
    """[[Parameter]] per overload, from pybind11's first docstring line or its numbered overloads:
    name(arg: type = default, ...) -> type."""
    doc = function.__doc__ or ""
    lines = [line for line in doc.splitlines() if re.match(rf"\d+\. {re.escape(name)}\(", line)]
    if not (doc.splitlines()[1:2] == ["Overloaded function."] and lines):
        lines = doc.splitlines()[:1]
    signatures = []
    for line in lines:
        line = re.sub(r"^\d+\. ", "", line)
        assert line.startswith(name + "("), f"{name}: no pybind11 signature in {doc!r}"
        inside = _top_level(line[len(name) + 1:], ")")[0]
        parameters, keyword_only = [], False
        for text in filter(None, (p.strip() for p in _top_level(inside, ","))):
            if text == "*":
                keyword_only = True
            elif text.startswith("**"):
                parameters.append(Parameter("**kwargs", text[2:]))
            elif text.startswith("*"):
                parameters.append(Parameter("*args", text[1:]))
                keyword_only = True
            else:
                declared, _, rest = text.partition(":")
                default = _top_level(rest, " = ")[1:]
                # Arguments bound without py::arg are named argN and cannot be passed by keyword.
                kind = ("keyword-only" if keyword_only else
                        "positional-only" if re.fullmatch(r"arg\d+", declared) else "positional")
                parameters.append(Parameter(kind, declared, " = ".join(default).strip() if default else None))
        signatures.append(parameters)
    return signatures


def _stub_signature(node: ast.FunctionDef) -> list:
    a = node.args
    positional = a.posonlyargs + a.args
    defaults = [None] * (len(positional) - len(a.defaults)) + a.defaults
    parameters = [Parameter("positional-only" if i < len(a.posonlyargs) else "positional", arg.arg, default)
                  for i, (arg, default) in enumerate(zip(positional, defaults))]
    if a.vararg:
        parameters.append(Parameter("*args", a.vararg.arg))
    parameters += [Parameter("keyword-only", arg.arg, default) for arg, default in zip(a.kwonlyargs, a.kw_defaults)]
    if a.kwarg:
        parameters.append(Parameter("**kwargs", a.kwarg.arg))
    return parameters


def _show(parameters: list) -> str:
    """Parameters as Python spells them: (self, arg0, /, name=..., *, flag=...)."""
    tokens, kinds = [], [p.kind for p in parameters]
    for i, p in enumerate(parameters):
        if p.kind == "keyword-only" and "keyword-only" not in kinds[:i] and "*args" not in kinds:
            tokens.append("*")
        tokens.append(p.token())
        if p.kind == "positional-only" and "positional-only" not in kinds[i + 1:]:
            tokens.append("/")
    return "(" + ", ".join(tokens) + ")"


def _literal(text: str):
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return Ellipsis


def _same(module: Parameter, stub: Parameter) -> bool:
    if (module.default is None) != (stub.default is None):
        return False
    if module.name == "self":
        return stub.name == "self"
    if module.kind == "positional-only":
        return stub.kind == "positional-only"
    if module.kind in ("*args", "**kwargs"):
        return stub.kind == module.kind
    return (module.kind, module.name) == (stub.kind, stub.name)


def _signature_problems(where: str, function, static: bool, stub_defs: list) -> list:
    name = where.rsplit(".", 1)[-1]
    module_signatures = _module_signatures(function, name)
    if len(module_signatures) != len(stub_defs):
        return [f"{where}: {len(module_signatures)} overloads in the module "
                f"{' '.join(map(_show, module_signatures))}, {len(stub_defs)} in the stubs "
                f"{' '.join(_show(_stub_signature(d)) for d in stub_defs)}"]
    problems = []
    for number, (module, node) in enumerate(zip(module_signatures, stub_defs), 1):
        stub = _stub_signature(node)
        label = where if len(stub_defs) == 1 else f"{where} (overload {number})"
        if static != ("staticmethod" in _decorators(node)):
            problems.append(f"{label}: {'static' if static else 'not static'} in the module, not in the stubs")
        if len(module) != len(stub) or not all(map(_same, module, stub)):
            problems.append(f"{label}: the module has {_show(module)}, the stubs {_show(stub)}")
            continue
        for m, s in zip(module, stub):
            if m.default is None or (stub_value := _literal(ast.unparse(s.default))) is Ellipsis:
                continue
            if (module_value := _literal(m.default)) is not Ellipsis and module_value != stub_value:
                problems.append(f"{label}: {m.name} defaults to {m.default} in the module, "
                                f"{ast.unparse(s.default)} in the stubs")
    return problems


# --- the tests ---------------------------------------------------------------------------------


def test_the_stubs_name_everything_the_package_exports():
    stubs = _stubs()
    declared = {*stubs.functions, *stubs.classes, *stubs.attributes, *stubs.values}
    assert [name for name in ibl.__all__ if name not in declared] == []
    assert [name for name in ibl.__all__ if not hasattr(ibl, name)] == []


def test_the_stubs_declare_what_the_module_has_and_nothing_else():
    stubs = _stubs()
    module = _module_names()
    declared = {*stubs.functions, *stubs.classes, *stubs.attributes}  # not the stubs' type aliases
    problems = [f"{name}: in the module, not in the stubs" for name in module if name not in declared]
    problems += [f"{name}: in the stubs, not in the module" for name in sorted(declared)
                 if name not in module and not name.startswith("_")]
    for name, value in module.items():
        if not isinstance(value, type) or name not in stubs.classes:
            continue
        if issubclass(value, BaseException):
            if _base_names(stubs.classes[name]) != [value.__base__.__name__]:
                problems.append(f"{name}: derives from {value.__base__.__name__} in the module, "
                                f"from {_base_names(stubs.classes[name])} in the stubs")
            continue
        real, stub = _module_class(value), _class_scope(stubs, name)
        if _is_pybind11_enum(value):
            stub_values = {k: _literal(ast.unparse(v)) for k, v in stub.values.items()}
            if stub_values != real.values:
                problems.append(f"{name}: members {real.values} in the module, {stub_values} in the stubs")
            continue
        for member in real.functions.keys() - stub.functions.keys():
            if member != "__repr__":  # object's, which the stubs inherit
                problems.append(f"{name}.{member}: a method in the module, not in the stubs")
        for member, writable in real.attributes.items():
            if member not in stub.attributes:
                problems.append(f"{name}.{member}: a property in the module, not in the stubs")
            elif stub.attributes[member] != writable:
                problems.append(f"{name}.{member}: {'writable' if writable else 'read-only'} in the module, "
                                f"not in the stubs")
        for member in {*stub.functions, *stub.attributes, *stub.values} - {*real.functions, *real.attributes}:
            if (name, member) not in STUB_ONLY:
                problems.append(f"{name}.{member}: in the stubs, not in the module")
    assert not problems, "\n".join(sorted(problems))


def test_the_stubs_give_every_function_and_method_its_module_signature():
    stubs = _stubs()
    problems = []
    for name, value in _module_names().items():
        if callable(value) and not isinstance(value, type) and name in stubs.functions:
            problems += _signature_problems(name, value, False, stubs.functions[name])
        elif isinstance(value, type) and name in stubs.classes and not _is_pybind11_enum(value):
            stub = _class_scope(stubs, name)
            for member, (function, static) in _module_class(value).functions.items():
                if member in stub.functions:
                    problems += _signature_problems(f"{name}.{member}", function, static, stub.functions[member])
    assert not problems, "\n".join(problems)
