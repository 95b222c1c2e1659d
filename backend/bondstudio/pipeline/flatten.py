"""Modules and vector bonds -> a plain scalar bond graph, the form every later stage reads.

Two expansions, in this order:

1. **Modules.** An element of a module type (``RigidBody``, ``CompliantJoint`` from
   ``bondstudio.elements.modules``, or ``module`` naming a submodel of the document's ``modules``) is
   replaced by the submodel's bond graph. Inner ids and names get the instance's prefix
   (``link1__w``), the submodel's parameters become model parameters (``link1__m``) whose values
   are the instance's, and outer bonds to the instance's ports are attached to the inner elements
   the ports name.
2. **Vector bonds.** A bond of dimension n stands for n scalar bonds (``b_x``, ``b_y``, ``b_z`` for
   n = 3, else ``b_1`` ... ``b_n``). Junctions on vector bonds become n junctions (``J_x`` ...); a
   one-port on a vector bond becomes n one-ports, coupled through their laws when its parameter is
   a matrix (I: [M] -> flows M^-1 p; C: [K] -> efforts K q; R: [R] -> efforts R f); a TF or MTF whose
   modulus is a matrix M (rows: port p2, columns: port p1) becomes a field of scalar MTFs between
   the components, f2 = M f1 and e1 = M^T e2. A scalar bond may attach to one component of a vector
   junction by naming it (``w_z``): the projection [0 0 1] of the paper.

The expansion works on the document's JSON data and never evaluates anything: expressions are
re-printed from their checked trees with renamed names (``expressions.unparse``).

Its size is counted first (:func:`expansion`: each module once, times its instances), so that a
few kB of nested modules that would expand to millions of elements are refused at once, naming
the module; the expansion loops call ``budget.checkpoint`` (the analysis time budget).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from bondstudio.core import expressions as ex
from bondstudio.core.budget import checkpoint
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.model.document import ModelDocument, Submodel

MAX_DEPTH = 8
#: Elements or bonds any expansion may reach, whatever the service's limits: a guard for the CLI
#: and scripts (the API refuses far earlier, at BONDSTUDIO_MAX_ELEMENTS / _MAX_BONDS). Expanding
#: is quadratic in the instances: 1,610 elements took 0.6 s, 8,192 took 9 s.
MAX_EXPANDED = 50_000
ONE_PORTS = ("Se", "Sf", "I", "C", "R")
TWO_PORTS = ("TF", "MTF", "GY", "MGY", "NCTF")
JUNCTIONS = ("0", "1")
#: Where an element's (port, component) of a vector bond attaches: -> (scalar element id, its port).
Attach = Callable[[str | None, int], tuple[str, str | None]]


def components(n: int) -> tuple[str, ...]:
    """Suffixes of the components of a vector of dimension n."""
    return ("x", "y", "z") if n == 3 else tuple(str(i + 1) for i in range(n))


@dataclass
class Flattening:
    """The scalar document and where each vector bond, vector element and module went."""

    document: ModelDocument
    vector_bonds: dict[str, list[str]] = field(default_factory=dict)
    vector_elements: dict[str, list[str]] = field(default_factory=dict)
    modules: dict[str, list[str]] = field(default_factory=dict)

    @property
    def changed(self) -> bool:
        return bool(self.vector_bonds or self.vector_elements or self.modules)


def module_types() -> dict[str, Callable[[dict[str, Any]], Submodel]]:
    """The library's module types: name -> function building the submodel of an instance."""
    from bondstudio.elements import modules as mechanics

    return {name: m.build for name, m in mechanics.MODULE_TYPES.items()}


def needs_flattening(doc: ModelDocument) -> bool:
    """Whether the document has modules or vector bonds or values (the module types looked up
    once, not per element: 10 ms of a 10,000-bond chain's analysis)."""
    if any(b.dimension > 1 for b in doc.bonds):
        return True
    types = module_types()
    return any(el.type == "module" or el.type in types for el in doc.elements) or any(
        isinstance(v, list) for el in doc.elements for v in el.parameters.values()
    )


def flatten(doc: ModelDocument) -> Flattening:
    """Expand modules and vector bonds; a document with neither is returned as it is.

    Refuses (ModelError ``too-large-expansion``) a document that would expand past
    :data:`MAX_EXPANDED` elements or bonds, before expanding anything (see :func:`expansion`).
    """
    if not needs_flattening(doc):
        return Flattening(doc)
    expansion(doc).check(MAX_EXPANDED, MAX_EXPANDED)
    data = doc.to_json_dict()
    modules: dict[str, list[str]] = {}
    _expand_modules(data, doc, modules)
    vector_bonds: dict[str, list[str]] = {}
    vector_elements: dict[str, list[str]] = {}
    _expand_vectors(data, vector_bonds, vector_elements)
    data.pop("modules", None)
    try:
        flat = ModelDocument.model_validate(data)
    except Exception as exc:  # an expansion that produced an invalid document is a bug or a bad module
        raise ModelError([Diagnostic("bad-module", f"the expanded model is not valid: {exc}")]) from None
    return Flattening(flat, vector_bonds, vector_elements, modules)


# --------------------------------------------------------------------------------------------
# Renaming expressions


def _rename_text(value: Any, rename_name: Callable[[str], str], rename_owner: Callable[[str], str], where: str) -> Any:
    """Rename the names in an expression (or a vector/matrix of them); numbers pass through."""
    if isinstance(value, list):
        return [_rename_text(v, rename_name, rename_owner, where) for v in value]
    if isinstance(value, (int, float)) or value is None:
        return value
    try:
        tree = ex.parse(value)
    except ex.ExpressionError as exc:
        raise ModelError([Diagnostic("bad-expression", f"{where}: {exc}", field=where)]) from None
    return ex.unparse(
        tree, lambda n: rename_name(n.name) if isinstance(n, ex.Name) else f"{rename_owner(n.owner)}.{n.attr}"
    )


# --------------------------------------------------------------------------------------------
# Modules


def _expand_modules(data: dict[str, Any], doc: ModelDocument, record: dict[str, list[str]]) -> None:
    """Replace module instances by their inner graphs, one nesting level per round.

    Each round indexes the bonds by the instance they attach to and rebuilds the element and
    bond lists once, so a round costs time in proportion to the model (rebuilding them per
    instance made 4,127 elements take 4.6 s).
    """
    types = module_types()
    parent_of: dict[str, str] = {}  # inner element id -> the instance it came from
    for depth in range(MAX_DEPTH + 1):
        instances = [el for el in data["elements"] if el["type"] == "module" or el["type"] in types]
        if not instances:
            return
        if depth == MAX_DEPTH:
            raise ModelError(
                [
                    Diagnostic(
                        "module-depth",
                        f"modules nest more than {MAX_DEPTH} deep",
                        elements=tuple(el["id"] for el in instances),
                    )
                ]
            )
        ends: dict[str, list[tuple[dict[str, Any], str]]] = {}
        for bond in data["bonds"]:
            for end in ("from", "to"):
                ends.setdefault(bond[end], []).append((bond, end))
        new_elements: list[dict[str, Any]] = []
        new_bonds: list[dict[str, Any]] = []
        for el in instances:
            checkpoint()
            sub = _submodel_of(el, doc, types)
            elements, bonds = _instantiate(data, el, sub, ends.get(el["id"], []))
            new_elements += elements
            new_bonds += bonds
            inner = [e["id"] for e in elements]
            record[el["id"]] = inner
            parent = parent_of.get(el["id"])
            while parent is not None:
                record[parent].extend(inner)
                parent = parent_of.get(parent)
            parent_of.update((i, el["id"]) for i in inner)
        expanded = {el["id"] for el in instances}
        data["elements"] = [e for e in data["elements"] if e["id"] not in expanded] + new_elements
        data["bonds"] = data["bonds"] + new_bonds


def _submodel_of(el: dict[str, Any], doc: ModelDocument, types) -> Submodel:
    if el["type"] != "module":
        try:
            return types[el["type"]](el)
        except ModelError:
            raise
        except (KeyError, TypeError, ValueError) as exc:
            raise ModelError(
                [Diagnostic("bad-module", f"element {el['id']}: {el['type']}: {exc}", elements=(el["id"],))]
            ) from None
    name = el.get("module")
    if not name or name not in doc.modules:
        known = ", ".join(doc.modules) or "none"
        raise ModelError(
            [
                Diagnostic(
                    "unknown-module",
                    f"element {el['id']}: module {name!r} is not in the document's modules (it has: {known})",
                    elements=(el["id"],),
                    field="module",
                )
            ]
        )
    return doc.modules[name]


# --------------------------------------------------------------------------------------------
# The size of an expansion, counted before expanding


@dataclass(frozen=True)
class Expansion:
    """How many scalar elements and bonds a graph (a document or a module) expands to, and the
    instance inside it that contributes most (its path of element ids and its module's name)."""

    elements: int
    bonds: int
    #: (instance path, module name, that instance's own Expansion) of the largest instance.
    largest: tuple[tuple[str, ...], str, Expansion] | None = None

    def culprit(self, max_elements: int, max_bonds: int) -> tuple[tuple[str, ...], str, Expansion] | None:
        """The innermost instance that alone is past a limit, following the largest instances
        down; else the largest instance at the top (many instances that only add up)."""
        found, node = None, self
        while node.largest is not None:
            path, name, sub = node.largest
            if sub.elements <= max_elements and sub.bonds <= max_bonds:
                break
            prefix = found[0] if found else ()
            found, node = (prefix + path, name, sub), sub
        return found or self.largest

    def check(self, max_elements: int, max_bonds: int, field: str = "modules") -> None:
        """ModelError ``too-large-expansion`` naming the module and instance past the limits."""
        if self.elements <= max_elements and self.bonds <= max_bonds:
            return
        what = "elements" if self.elements > max_elements else "bonds"
        total, limit = (self.elements, max_elements) if what == "elements" else (self.bonds, max_bonds)
        culprit = self.culprit(max_elements, max_bonds)
        if culprit is None:  # only vector bonds: no module to name
            raise ModelError(
                [
                    Diagnostic(
                        "too-large-expansion",
                        f"the model's vector bonds expand to {total} scalar {what}, more than the limit of {limit}",
                        hint="use fewer or smaller vector bonds",
                    )
                ]
            )
        path, name, sub = culprit
        raise ModelError(
            [
                Diagnostic(
                    "too-large-expansion",
                    f"module {name} (instance {'/'.join(path)}) expands to {sub.elements} elements and {sub.bonds} bonds; "
                    f"the whole model to {self.elements} elements and {self.bonds} bonds, more {what} than the limit of {limit}",
                    elements=(path[0],),
                    field=None if name in module_types() else f"{field}.{name}",
                    hint="nest fewer instances of the module (each level multiplies them), or raise BONDSTUDIO_MAX_ELEMENTS / _MAX_BONDS",
                )
            ]
        )


def expansion(doc: ModelDocument) -> Expansion:
    """Count what ``flatten`` would make of the document, without expanding: each module is
    counted once (memoised by name) and its count multiplied by its instances, so 8 levels of 8
    instances are counted in microseconds, not expanded for hours. Vector bonds count n scalar
    bonds and make n copies of the elements on them (an MTF field of a matrix modulus: one MTF
    per entry). A module that contains itself is a ModelError (``module-cycle``)."""
    types = module_types()
    memo: dict[str, Expansion] = {}

    def of_module(name: str, trail: tuple[str, ...]) -> Expansion:
        if name in trail:
            loop = " > ".join((*trail[trail.index(name) :], name))
            raise ModelError(
                [
                    Diagnostic(
                        "module-cycle",
                        f"module {name} contains itself ({loop})",
                        field=f"modules.{name}",
                        hint="a module may not use itself, directly or through others",
                    )
                ]
            )
        if name not in memo:
            sub = doc.modules[name]
            memo[name] = of_graph(sub.elements, sub.bonds, (*trail, name))
        return memo[name]

    def of_graph(elements, bonds, trail: tuple[str, ...]) -> Expansion:
        n_el, n_bonds = _vector_size(elements, bonds)
        largest = None
        for el in elements:
            if el.type == "module" and el.module in doc.modules:
                sub, name = of_module(el.module, trail), el.module
            elif el.type in types:
                try:
                    built = types[el.type](el.model_dump(mode="json", by_alias=True, exclude_none=True))
                except (ModelError, KeyError, TypeError, ValueError):
                    continue  # flatten reports the bad instance
                sub, name = of_graph(built.elements, built.bonds, trail), el.type
            else:
                continue
            n_el += sub.elements
            n_bonds += sub.bonds
            if largest is None or sub.elements + sub.bonds > largest[2].elements + largest[2].bonds:
                largest = ((el.id,), name, sub)
        return Expansion(n_el, n_bonds, largest)

    return of_graph(doc.elements, doc.bonds, ())


def _vector_size(elements, bonds) -> tuple[int, int]:
    """Scalar elements and bonds of one graph's own (non-module) elements and its bonds."""
    dims: dict[str, int] = {}
    n_bonds = 0
    for b in bonds:
        n_bonds += b.dimension
        for end, port in ((b.from_, b.from_port), (b.to, b.to_port)):
            key = f"{end}:{port}" if port else end
            dims[key] = max(dims.get(key, 1), b.dimension)
            dims[end] = max(dims.get(end, 1), b.dimension)
    types = module_types()
    n_el = 0
    for el in elements:
        if el.type == "module" or el.type in types:
            continue
        n = dims.get(el.id, 1)
        if el.type in TWO_PORTS and isinstance(el.parameters.get("modulus"), list):
            n1, n2 = dims.get(f"{el.id}:p1", 1), dims.get(f"{el.id}:p2", 1)
            n_el += n1 * n2 + n1 + n2
            n_bonds += 2 * n1 * n2
        else:
            n_el += n
    return n_el, n_bonds


@dataclass
class ModuleInstance:
    """A module element and its submodel, as ``flatten`` expands it (see ``instance_submodel``)."""

    path: list[str]
    element: dict[str, Any]
    submodel: Submodel
    #: The bonds of the graph the instance sits in (the document's, or its parent module's).
    outer_bonds: list[dict[str, Any]]

    @property
    def prefix(self) -> str:
        """What ``flatten`` puts before the instance's inner names: ``link1__``."""
        return "".join(f"{p}__" for p in self.path)


def instance_submodel(doc: ModelDocument, path: list[str]) -> ModuleInstance:
    """The module instance at ``path`` (an element id of the document, then the ids of instances
    nested inside it, outermost first) and its submodel. Raises ModelError naming the element
    when there is no element of that id or it is not a module (``field`` is ``path[i]``)."""
    types = module_types()
    data = doc.to_json_dict()
    elements, bonds = data["elements"], data["bonds"]
    where = "the model"
    found: ModuleInstance | None = None
    for i, eid in enumerate(path):
        el = next((e for e in elements if e["id"] == eid), None)
        if el is None:
            raise ModelError(
                [
                    Diagnostic(
                        "unknown-element",
                        f"element {eid}: there is no element {eid} in {where}",
                        elements=(eid,),
                        field=f"path[{i}]",
                        hint="name a module element of the graph",
                    )
                ]
            )
        if el["type"] != "module" and el["type"] not in types:
            known = ", ".join([*types, "module"])
            raise ModelError(
                [
                    Diagnostic(
                        "not-a-module",
                        f"element {eid}: a {el['type']} is not a module and has no inner graph",
                        elements=(eid,),
                        field=f"path[{i}]",
                        hint=f"open an element of a module type ({known})",
                    )
                ]
            )
        sub = _submodel_of(el, doc, types)
        found = ModuleInstance(list(path[: i + 1]), el, sub, bonds)
        inner = sub.model_dump(mode="json", by_alias=True, exclude_none=True)
        elements, bonds = inner["elements"], inner["bonds"]
        where = f"module {eid}"
    if found is None:
        raise ModelError([Diagnostic("unknown-element", "name the module element to open", field="path")])
    return found


def _instantiate(
    data: dict[str, Any], inst: dict[str, Any], sub: Submodel, ends: list[tuple[dict[str, Any], str]]
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """One module element's prefixed inner graph: its parameters, observers and outputs go into
    ``data``, the outer bonds at ``ends`` (bond, which end) are moved to the inner elements the
    ports name; returns the inner elements and bonds (the caller puts them in the graph)."""
    iid = inst["id"]
    prefix = f"{iid}__"
    inner_ids = {e.id for e in sub.elements} | {b.id for b in sub.bonds}
    names = set(sub.parameters) | {o.name for o in sub.observers} | set(sub.outputs)
    vector_ids = {e.id for e in sub.elements}

    def owner(o: str) -> str:
        if o in inner_ids:
            return prefix + o
        base, _, comp = o.rpartition("_")
        if base in vector_ids and comp:
            return prefix + o
        return o

    def name(n: str) -> str:
        return prefix + n if n in names else n

    overrides = dict(inst.get("parameters", {}))
    unknown = [k for k in overrides if k not in sub.parameters]
    if unknown and inst["type"] == "module":
        raise ModelError(
            [
                Diagnostic(
                    "unknown-parameter",
                    f"element {iid}: the module has no parameter {unknown[0]!r} "
                    f"(it has: {', '.join(sub.parameters) or 'none'})",
                    elements=(iid,),
                    field=f"parameters.{unknown[0]}",
                )
            ]
        )
    # A library module's parameters already hold the instance's expressions (outer names); a user
    # submodel's defaults are written in its own names.
    library = inst["type"] != "module"
    for pname, par in sub.parameters.items():
        value = overrides.get(pname, par.value) if not library else par.value
        if pname not in overrides and not library:
            value = _rename_text(value, name, owner, f"{iid}.parameters.{pname}")
        entry = {"value": value, "unit": par.unit, "description": f"{iid}: {par.description}".strip(": ")}
        if par.min is not None and par.max is not None:
            entry["min"], entry["max"] = par.min, par.max
        data["parameters"][prefix + pname] = entry

    new_elements = []
    for e in sub.elements:
        d = e.model_dump(mode="json", by_alias=True, exclude_none=True)
        d["id"] = prefix + e.id
        if e.label:
            d["label"] = prefix + e.label  # symbols in the equations name the instance
        d["parameters"] = {
            k: _rename_text(v, name, owner, f"{d['id']}.parameters.{k}") for k, v in e.parameters.items()
        }
        if e.initial is not None:
            d["initial"] = _rename_text(e.initial, name, owner, f"{d['id']}.initial")
        if e.points:
            d["points"] = {k: _rename_text(v, name, owner, f"{d['id']}.points.{k}") for k, v in e.points.items()}
        new_elements.append(d)
    new_bonds = []
    for b in sub.bonds:
        d = b.model_dump(mode="json", by_alias=True, exclude_none=True)
        d["id"], d["from"], d["to"] = prefix + b.id, owner(b.from_), owner(b.to)
        new_bonds.append(d)
    for o in sub.observers:
        data.setdefault("observers", []).append(
            {
                "name": prefix + o.name,
                "integrand": _rename_text(o.integrand, name, owner, f"{iid}.observers.{o.name}"),
                "initial": _rename_text(o.initial, name, owner, f"{iid}.observers.{o.name}.initial"),
                "unit": o.unit,
                "description": f"{iid}: {o.description}".strip(": "),
            }
        )
    for oname, out in sub.outputs.items():
        data.setdefault("outputs", {})[prefix + oname] = {
            "expression": _rename_text(out.expression, name, owner, f"{iid}.outputs.{oname}"),
            "unit": out.unit,
            "description": f"{iid}: {out.description}".strip(": "),
        }

    # outer bonds to the instance's ports
    for bond, end in ends:
        port_name = bond.get(f"{end}_port")
        port = sub.ports.get(port_name) if port_name else None
        if port is None:
            known = ", ".join(sub.ports) or "none"
            raise ModelError(
                [
                    Diagnostic(
                        "bad-port",
                        f"bond {bond['id']}: {inst['type']} {iid} has no port {port_name!r} (its ports: {known})",
                        bonds=(bond["id"],),
                        elements=(iid,),
                        field=f"bonds.{bond['id']}.{end}_port",
                    )
                ]
            )
        dim = bond.get("dimension", 1)
        if dim != port.dimension:
            raise ModelError(
                [
                    Diagnostic(
                        "bad-dimension",
                        f"bond {bond['id']}: port {port_name} of {iid} has dimension {port.dimension}, the bond {dim}",
                        bonds=(bond["id"],),
                        elements=(iid,),
                        field=f"bonds.{bond['id']}.dimension",
                    )
                ]
            )
        bond[end] = prefix + port.element
        if port.port:
            bond[f"{end}_port"] = port.port
        else:
            bond.pop(f"{end}_port", None)
    return new_elements, new_bonds


# --------------------------------------------------------------------------------------------
# Vector bonds


def _is_zero(v: Any) -> bool:
    if isinstance(v, (int, float)):
        return v == 0
    try:
        t = ex.parse(v)
    except ex.ExpressionError:
        return False
    return isinstance(t, ex.Num) and t.value == 0.0


def _p(v: Any) -> str:
    return f"({v})"


def _inverse(m: list[list[Any]], where: str) -> list[list[str]]:
    """The inverse of a (symbolic) matrix as expression texts: diagonal of any size, else up to 3x3."""
    n = len(m)
    if all(_is_zero(m[i][j]) for i in range(n) for j in range(n) if i != j):
        return [[f"1/{_p(m[i][i])}" if i == j else "0" for j in range(n)] for i in range(n)]
    if n == 2:
        (a, b), (c, d) = m
        det = f"({_p(a)}*{_p(d)} - {_p(b)}*{_p(c)})"
        return [[f"{_p(d)}/{det}", f"-{_p(b)}/{det}"], [f"-{_p(c)}/{det}", f"{_p(a)}/{det}"]]
    if n == 3:

        def c(i, j):  # cofactor
            r = [k for k in range(3) if k != i]
            s = [k for k in range(3) if k != j]
            minor = f"({_p(m[r[0]][s[0]])}*{_p(m[r[1]][s[1]])} - {_p(m[r[0]][s[1]])}*{_p(m[r[1]][s[0]])})"
            return minor if (i + j) % 2 == 0 else f"(-{minor})"

        det = "(" + " + ".join(f"{_p(m[0][j])}*{c(0, j)}" for j in range(3)) + ")"
        return [[f"{c(j, i)}/{det}" for j in range(3)] for i in range(3)]
    raise ModelError(
        [
            Diagnostic(
                "bad-matrix",
                f"{where}: a full matrix above 3x3 cannot be inverted here; give a diagonal one",
                field=where,
            )
        ]
    )


def _matrix(value: Any, n: int, where: str, element: str) -> list[list[Any]] | None:
    """A parameter as an n x n matrix (None when it is a plain value for every component)."""
    if not isinstance(value, list):
        return None
    if all(not isinstance(v, list) for v in value):
        if len(value) != n:
            raise ModelError(
                [
                    Diagnostic(
                        "bad-dimension",
                        f"element {element}: {where} has {len(value)} entries, the bond {n}",
                        elements=(element,),
                        field=where,
                    )
                ]
            )
        return [[value[i] if i == j else 0 for j in range(n)] for i in range(n)]
    if len(value) != n or any(not isinstance(r, list) or len(r) != n for r in value):
        raise ModelError(
            [
                Diagnostic(
                    "bad-dimension",
                    f"element {element}: {where} must be a {n}x{n} matrix",
                    elements=(element,),
                    field=where,
                )
            ]
        )
    return value


def _sum(terms: list[str]) -> str:
    return " + ".join(terms) if terms else "0"


def _expand_vectors(
    data: dict[str, Any], vector_bonds: dict[str, list[str]], vector_elements: dict[str, list[str]]
) -> None:
    elements = {e["id"]: e for e in data["elements"]}
    bonds = data["bonds"]
    problems: list[Diagnostic] = []
    dim_of: dict[str, int] = {}  # element id -> dimension of its vector bonds
    for b in bonds:
        n = b.get("dimension", 1)
        if n == 1:
            continue
        for end in ("from", "to"):
            el_id = b[end]
            el = elements.get(el_id)
            if el is None:
                continue  # reported by the graph stage
            port = b.get(f"{end}_port")
            key = el_id if el["type"] not in TWO_PORTS else f"{el_id}:{port}"
            if key in dim_of and dim_of[key] != n and el["type"] in JUNCTIONS:
                problems.append(
                    Diagnostic(
                        "bad-dimension",
                        f"junction {el_id} joins bonds of dimensions {dim_of[key]} and {n}",
                        elements=(el_id,),
                        bonds=(b["id"],),
                        hint="attach a scalar bond to one component (e.g. J_z), or use an MTF projection",
                    )
                )
            dim_of[key] = n
    for b in bonds:  # a scalar bond that names one component (w_z) makes its junction a vector one
        for end in ("from", "to"):
            name = b[end]
            base, _, comp = name.rpartition("_")
            if name in elements or base not in elements or elements[base]["type"] not in JUNCTIONS:
                continue
            n = 3 if comp in ("x", "y", "z") else int(comp) if comp.isdigit() else None
            if n is not None:
                dim_of[base] = max(dim_of.get(base, n), n)
    if problems:
        raise ModelError(problems)

    new_elements: list[dict[str, Any]] = []
    replaced: set[str] = set()
    # where each (element, port) of a vector bond attaches component c: element id -> fn(port, c) -> (id, port)
    attach: dict[str, Attach] = {}

    for el in data["elements"]:
        checkpoint()
        eid, etype = el["id"], el["type"]
        if etype in JUNCTIONS and eid in dim_of:
            n = dim_of[eid]
            comps = components(n)
            parts = [{"id": f"{eid}_{c}", "type": etype, "label": f"{el.get('label') or eid}_{c}"} for c in comps]
            new_elements += parts
            replaced.add(eid)
            vector_elements[eid] = [p["id"] for p in parts]
            attach[eid] = lambda port, i, eid=eid, comps=comps: (f"{eid}_{comps[i]}", None)
        elif etype in ONE_PORTS and eid in dim_of:
            n = dim_of[eid]
            parts = _one_port_field(el, n, bonds, problems)
            new_elements += parts
            replaced.add(eid)
            vector_elements[eid] = [p["id"] for p in parts]
            attach[eid] = lambda port, i, eid=eid, comps=components(n): (f"{eid}_{comps[i]}", port)
        elif etype in TWO_PORTS and (f"{eid}:p1" in dim_of or f"{eid}:p2" in dim_of):
            n1, n2 = dim_of.get(f"{eid}:p1", 1), dim_of.get(f"{eid}:p2", 1)
            inward = {port: any(b["to"] == eid and b.get("to_port") == port for b in bonds) for port in ("p1", "p2")}
            parts, fn = _two_port_field(el, n1, n2, inward["p1"], not inward["p2"], problems)
            new_elements += parts
            replaced.add(eid)
            vector_elements[eid] = [p["id"] for p in parts]
            if fn is not None:  # None: a problem was reported, raised below
                attach[eid] = fn
    if problems:
        raise ModelError(problems)

    out_bonds = []
    for b in bonds:
        n = b.get("dimension", 1)
        if n == 1:
            for end in ("from", "to"):
                if b[end] in attach:  # a scalar bond on an expanded element: only a 1x1 two-port side
                    b[end], port = attach[b[end]](b.get(f"{end}_port"), 0)
                    _set_port(b, end, port)
            out_bonds.append(b)
            continue
        comps = components(n)
        ids = []
        for i, c in enumerate(comps):
            nb = {"id": f"{b['id']}_{c}", "from": b["from"], "to": b["to"]}
            if "causality" in b:  # a stroke chosen by hand holds on every component
                nb["causality"] = b["causality"]
            for end in ("from", "to"):
                port = b.get(f"{end}_port")
                if b[end] in attach:
                    nb[end], port = attach[b[end]](port, i)
                _set_port(nb, end, port)
            out_bonds.append(nb)
            ids.append(nb["id"])
        vector_bonds[b["id"]] = ids
    data["elements"] = [e for e in data["elements"] if e["id"] not in replaced] + new_elements
    data["bonds"] = out_bonds + [nb for e in new_elements for nb in e.pop("_bonds", [])]


def _set_port(bond: dict[str, Any], end: str, port: str | None) -> None:
    if port:
        bond[f"{end}_port"] = port
    else:
        bond.pop(f"{end}_port", None)


def _one_port_field(
    el: dict[str, Any], n: int, bonds: list[dict[str, Any]], problems: list[Diagnostic]
) -> list[dict[str, Any]]:
    eid, etype = el["id"], el["type"]
    comps = components(n)
    params = el.get("parameters", {})
    bond = next(b for b in bonds if eid in (b["from"], b["to"]) and b.get("dimension", 1) == n)
    sign = "" if bond["to"] == eid else "-"
    parts = [{"id": f"{eid}_{c}", "type": etype, "parameters": {}} for c in comps]
    initial = el.get("initial")
    for i, part in enumerate(parts):
        if isinstance(initial, list):
            if len(initial) != n:
                problems.append(
                    Diagnostic(
                        "bad-dimension",
                        f"element {eid}: initial has {len(initial)} entries, the bond {n}",
                        elements=(eid,),
                        field="initial",
                    )
                )
            else:
                part["initial"] = initial[i]
        elif initial is not None:
            part["initial"] = initial
        if el.get("label"):
            part["label"] = f"{el['label']}_{comps[i]}"
    coupled = {
        "I": ("inertance", "flow_law", "p"),
        "C": ("stiffness", "effort_law", "q"),
        "R": ("resistance", "effort_law", None),
    }
    for pname, value in params.items():
        matrix = _matrix(value, n, f"parameters.{pname}", eid)
        if matrix is None:
            for part in parts:
                part["parameters"][pname] = value
            continue
        if all(_is_zero(matrix[i][j]) for i in range(n) for j in range(n) if i != j) or etype in ("Se", "Sf"):
            if etype in ("Se", "Sf") and not all(_is_zero(matrix[i][j]) for i in range(n) for j in range(n) if i != j):
                problems.append(
                    Diagnostic(
                        "bad-dimension",
                        f"element {eid}: a source takes a vector, not a matrix",
                        elements=(eid,),
                        field=f"parameters.{pname}",
                    )
                )
            for i, part in enumerate(parts):
                part["parameters"][pname] = matrix[i][i]
            continue
        if etype == "C" and pname == "compliance":
            matrix, pname = _inverse(matrix, f"elements.{eid}.parameters.compliance"), "stiffness"
        if etype == "I" and pname == "inertance":
            matrix = _inverse(matrix, f"elements.{eid}.parameters.inertance")
        if etype not in coupled or coupled[etype][0] != pname:
            problems.append(
                Diagnostic(
                    "bad-matrix",
                    f"element {eid}: parameter {pname} cannot be a matrix",
                    elements=(eid,),
                    field=f"parameters.{pname}",
                )
            )
            continue
        _, law, state = coupled[etype]
        for i, part in enumerate(parts):
            terms = []
            for j in range(n):
                if _is_zero(matrix[i][j]):
                    continue
                if state:
                    var = f"{eid}_{comps[j]}.{state}"
                else:
                    var = "f" if j == i else f"{sign}{bond['id']}_{comps[j]}.f"
                terms.append(f"{_p(matrix[i][j])}*{_p(var)}")
            part["parameters"] = {law: _sum(terms)}
    return parts


def _two_port_field(
    el: dict[str, Any], n1: int, n2: int, p1_in: bool, p2_out: bool, problems: list[Diagnostic]
) -> tuple[list[dict[str, Any]], Attach | None]:
    """A TF/MTF on vector ports. With a matrix modulus: 1-junctions for the components of p1,
    0-junctions for those of p2 and a scalar MTF for each non-zero entry. The inner bonds point
    the way the outer ones do, so the signs are those of a scalar two-port: f2 = M f1 for bonds
    drawn in at p1 and out at p2, a flow's sign flipping where a bond is drawn the other way."""
    eid, etype = el["id"], el["type"]
    params = el.get("parameters", {})
    modulus = params.get("modulus", 1.0)
    if not isinstance(modulus, list):
        if n1 != n2:
            problems.append(
                Diagnostic(
                    "bad-dimension",
                    f"element {eid}: ports of dimensions {n1} and {n2} need a {n2}x{n1} matrix modulus",
                    elements=(eid,),
                    field="parameters.modulus",
                )
            )
            return [], None
        comps = components(n1)
        parts = [{"id": f"{eid}_{c}", "type": etype, "parameters": dict(params)} for c in comps]
        return parts, (lambda port, i: (f"{eid}_{comps[i]}", port))
    if etype not in ("TF", "MTF"):
        problems.append(
            Diagnostic(
                "bad-matrix",
                f"element {eid}: only TF and MTF take a matrix modulus",
                elements=(eid,),
                field="parameters.modulus",
            )
        )
        return [], None
    rows = modulus if isinstance(modulus[0], list) else [modulus]
    if len(rows) != n2 or any(len(r) != n1 for r in rows):
        problems.append(
            Diagnostic(
                "bad-dimension",
                f"element {eid}: the modulus must be {n2}x{n1} (rows: port p2, columns: port p1)",
                elements=(eid,),
                field="parameters.modulus",
            )
        )
        return [], None
    c1, c2 = components(n1), components(n2)
    parts: list[dict[str, Any]] = []
    inside_in, inside_out = {}, {}
    for j in range(n1):
        if all(_is_zero(rows[i][j]) for i in range(n2)):
            inside_in[j] = (f"{eid}__free_{c1[j]}", None)
            parts.append(
                {
                    "id": f"{eid}__free_{c1[j]}",
                    "type": "Se",
                    "parameters": {"effort": 0.0},
                    "description": f"{eid}: no effort on component {c1[j]} of p1 (zero column)",
                }
            )
        else:
            inside_in[j] = (f"{eid}__in_{c1[j]}", None)
            parts.append({"id": f"{eid}__in_{c1[j]}", "type": "1"})
    for i in range(n2):
        if all(_is_zero(rows[i][j]) for j in range(n1)):
            inside_out[i] = (f"{eid}__none_{c2[i]}", None)
            parts.append(
                {
                    "id": f"{eid}__none_{c2[i]}",
                    "type": "Sf",
                    "parameters": {"flow": 0.0},
                    "description": f"{eid}: no flow on component {c2[i]} of p2 (zero row)",
                }
            )
        else:
            inside_out[i] = (f"{eid}__out_{c2[i]}", None)
            parts.append({"id": f"{eid}__out_{c2[i]}", "type": "0"})
    field_bonds = []
    for i in range(n2):
        for j in range(n1):
            if _is_zero(rows[i][j]):
                continue
            tid = f"{eid}__{c2[i]}{c1[j]}"
            parts.append({"id": tid, "type": "MTF", "parameters": {"modulus": rows[i][j]}})
            jin, jout = f"{eid}__in_{c1[j]}", f"{eid}__out_{c2[i]}"
            field_bonds.append(
                {"id": f"{tid}_in", "from": jin, "to": tid, "to_port": "p1"}
                if p1_in
                else {"id": f"{tid}_in", "from": tid, "from_port": "p1", "to": jin}
            )
            field_bonds.append(
                {"id": f"{tid}_out", "from": tid, "from_port": "p2", "to": jout}
                if p2_out
                else {"id": f"{tid}_out", "from": jout, "to": tid, "to_port": "p2"}
            )
    if parts:
        parts[0]["_bonds"] = field_bonds

    def fn(port: str | None, i: int) -> tuple[str, str | None]:
        return inside_in[i] if port == "p1" else inside_out[i]

    return parts, fn
