"""Stage 2, flatten: one flat list of scalar equations over named variables.

From the instance tree this stage builds
- connection equations (Modelica Spec 3.6, ch. 9): per connection set the potentials are
  equal and the flows sum to zero (inside connectors +, outside connectors -); a flow of an
  inside connector that appears in no connection is zero;
- over-determined records (orientation objects): the virtual connection graph from root /
  potential_root / branch declarations and connect statements, a spanning tree (networkx,
  Kruskal with branches and definite roots weighted 0, connections 1, potential roots last,
  lowest priority first), full equalities on tree edges and only the equality-constraint
  residue on a connection that closes a loop (Spec 9.4);
- every component's equations, initial equations, when-clauses and asserts;
- event relations: each relation (<, <=, >, >=) outside noEvent/smooth becomes a condition
  symbol, frozen between events, with its crossing function.

``str(flat)`` lists variables, equations with the component that declared them, conditions,
when-clauses and the loop cuts.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import networkx as nx

from ..lang.component import (Assert, Component, Connector, ModelError, Record, Reinit,
                              Terminate, When)
from ..lang.expressions import SX, active_table
from .instantiate import InstanceTree


@dataclass
class FlatVariable:
    name: str
    sym: SX
    variability: str        # 'continuous' or 'discrete'
    vtype: type
    start: float | None
    fixed: bool
    nominal: float | None
    min: float | None
    max: float | None
    unit: str
    description: str
    state_select: str
    causality: str
    owner: str              # full name of the declaring component ('' = the model)
    start_expr: SX | None = None   # a start value given as a parameter expression
    start_modified: bool = False   # the start value comes from a modifier, not a declaration


@dataclass
class FlatEquation:
    residual: SX            # scalar; the equation is residual = 0
    origin: str             # component full name, or 'connect(a, b)'
    text: str
    kind: str = "component"  # component, binding, connection, flow-zero, loop-residue
    #: variables this equation had that alias elimination replaced by constants
    eliminated: tuple = ()

    def describe(self) -> str:
        where = f"{self.origin}" if self.origin else "the model"
        return f"{self.text}   [{self.kind}, {where}]"


@dataclass
class Condition:
    """A relation frozen between events: true iff zero > 0 (strict) or zero >= 0."""

    sym: SX
    zero: SX
    strict: bool
    origin: str
    text: str


@dataclass
class FlatWhen:
    condition: SX
    reinits: list           # [(state symbol, expression)]
    assignments: list       # [(discrete variable symbol, expression)]
    terminate: str | None
    origin: str


@dataclass
class FlatAssert:
    condition: SX
    message: str
    level: str
    origin: str


@dataclass
class LoopCut:
    a: str
    b: str
    origin: str

    def __str__(self):
        return f"connect({self.a}, {self.b}) in {self.origin or 'the model'}"


class ConnectionGraph:
    """The virtual connection graph of over-determined records and its spanning tree."""

    def __init__(self):
        self.nodes: dict[str, Record] = {}
        self.edges: list[tuple[str, str, str, str]] = []  # (a, b, kind, origin)
        self.definite_roots: list[str] = []
        self.potential_roots: dict[str, int] = {}
        self.roots: list[str] = []
        self.tree_edges: list[tuple[str, str, str, str]] = []
        self.cuts: list[LoopCut] = []
        self.depth: dict[str, int] = {}
        self.branch_partner: dict[str, str] = {}
        self.tree = nx.Graph()      # the spanning tree (nodes: record names and "<root>")

    def add(self, rec: Record):
        self.nodes.setdefault(rec._full, rec)
        return rec._full

    def solve(self):
        g = nx.MultiGraph()
        g.add_node("<root>")
        for n in self.nodes:
            g.add_node(n)
        big = len(self.edges) + 10
        for i, (a, b, kind, origin) in enumerate(self.edges):
            g.add_edge(a, b, key=i, weight=0 if kind == "branch" else 1)
        for r in self.definite_roots:
            g.add_edge("<root>", r, key=f"root:{r}", weight=0)
        for r, prio in self.potential_roots.items():
            if r not in self.definite_roots:
                g.add_edge("<root>", r, key=f"proot:{r}", weight=big + prio)
        tree = self.tree
        tree.add_nodes_from(g.nodes)
        in_tree = set()
        for u, v, key, _ in nx.minimum_spanning_edges(g, algorithm="kruskal", keys=True,
                                                       data=True):
            tree.add_edge(u, v)
            in_tree.add(key)
            if isinstance(key, str):
                self.roots.append(key.split(":", 1)[1])
        for i, e in enumerate(self.edges):
            if i in in_tree:
                self.tree_edges.append(e)
            elif e[2] == "branch":
                raise ModelError(f"the branches of over-determined records {e[0]} and {e[1]} "
                                 f"({e[3]}) form a loop without any connect(): a component "
                                 f"computes an orientation from itself")
            else:
                self.cuts.append(LoopCut(e[0], e[1], e[3]))
        self.depth = nx.single_source_shortest_path_length(tree, "<root>")
        unrooted = [n for n in self.nodes if n not in self.depth]
        if unrooted:
            raise ModelError("over-determined records without a root: " + ", ".join(unrooted[:6])
                             + " (connect them to a component that declares root(), e.g. a "
                               "World, or give one potential_root())")

    def loop_components(self, cut: LoopCut) -> list:
        """The components the kinematic loop closed by ``cut`` runs through, in order along
        it. Each record on the spanning tree's path from cut.a to cut.b counts for the
        outermost component around it that holds a record on the path itself (a body's inner
        frames count as the body; the model itself is left out)."""
        path = [n for n in nx.shortest_path(self.tree, cut.a, cut.b) if n != "<root>"]
        holders = {id(_owner_component(self.nodes[n])) for n in path}
        owners = []
        for name in path:
            c = a = _owner_component(self.nodes[name])
            while a._parent is not None:
                if id(a) in holders and a._parent is not None:
                    c = a
                a = a._parent
            if c._parent is not None and c not in owners:
                owners.append(c)
        return owners

    def is_root(self, rec: Record) -> bool:
        return rec._full in self.roots

    def rooted(self, rec: Record) -> bool:
        name = rec._full
        other = self.branch_partner.get(name)
        if other is None:
            raise ModelError(f"rooted({name}) needs a branch({name}, ...) in the same component")
        return self.depth[name] < self.depth[other]

    def __str__(self):
        lines = [f"connection graph: {len(self.nodes)} over-determined records, "
                 f"roots: {', '.join(self.roots) or 'none'}"]
        for c in self.cuts:
            lines.append(f"  loop cut at {c} (equality-constraint residue)")
        return "\n".join(lines)


@dataclass
class FlatModel:
    name: str
    tree: InstanceTree
    variables: dict[str, FlatVariable]
    equations: list[FlatEquation]
    initial_equations: list[FlatEquation]
    whens: list[FlatWhen]
    asserts: list[FlatAssert]
    conditions: list[Condition]
    graph: ConnectionGraph
    inputs: list[str] = field(default_factory=list)

    @property
    def table(self):
        return self.tree.table

    @property
    def parameters(self) -> dict[str, float]:
        return self.tree.values

    def __str__(self):
        lines = [f"flat model {self.name}: {len(self.variables)} variables, "
                 f"{len(self.equations)} equations, {len(self.initial_equations)} initial "
                 f"equations, {len(self.conditions)} event conditions, {len(self.whens)} when"]
        lines.append("variables:")
        for v in self.variables.values():
            extra = []
            if v.start is not None:
                extra.append(f"start={v.start:g}")
            if v.fixed:
                extra.append("fixed")
            if v.state_select != "default":
                extra.append(f"state_select={v.state_select}")
            if v.variability == "discrete":
                extra.append("discrete")
            if v.causality != "local":
                extra.append(v.causality)
            lines.append(f"  {v.name}" + (f" [{v.unit}]" if v.unit else "") +
                         (f" ({', '.join(extra)})" if extra else ""))
        lines.append("equations:")
        lines += [f"  {i}: {e.describe()}" for i, e in enumerate(self.equations)]
        if self.initial_equations:
            lines.append("initial equations:")
            lines += [f"  {i}: {e.describe()}" for i, e in enumerate(self.initial_equations)]
        if self.conditions:
            lines.append("event conditions:")
            lines += [f"  {c.sym.name()}: {c.text}   [{c.origin}]" for c in self.conditions]
        if self.whens:
            lines.append("when-clauses:")
            for w in self.whens:
                lines.append(f"  when {w.condition} ({w.origin}): " + "; ".join(
                    [f"reinit({s}, {e})" for s, e in w.reinits] +
                    [f"{s} := {e}" for s, e in w.assignments] +
                    ([f"terminate({w.terminate!r})"] if w.terminate else [])))
        if self.graph.nodes:
            lines.append(str(self.graph))
        return "\n".join(lines)


def _short(expr, limit=160):
    s = str(expr)
    return s if len(s) <= limit else s[:limit - 3] + "..."


class _UnionFind:
    def __init__(self):
        self.parent = {}

    def find(self, x):
        self.parent.setdefault(x, x)
        root = x
        while self.parent[root] != root:
            root = self.parent[root]
        while self.parent[x] != root:
            self.parent[x], x = root, self.parent[x]
        return root

    def union(self, a, b):
        ra, rb = self.find(a), self.find(b)
        if ra != rb:
            self.parent[rb] = ra

    def groups(self):
        out = {}
        for x in self.parent:
            out.setdefault(self.find(x), []).append(x)
        return list(out.values())


def _owner_component(obj) -> Component:
    """The component that holds connector obj (skipping connectors that hold connectors)."""
    c = obj._parent
    while isinstance(c, (Connector, Record)) and c._parent is not None:
        c = c._parent
    return c


def _role(comp: Component, holder: Component, what: str) -> str:
    if holder is comp:
        return "outside"
    if holder is not None and holder._parent is comp:
        return "inside"
    raise ModelError(f"connect() in {type(comp).__name__} '{comp.full_name()}' refers to {what}, "
                     f"which is neither a connector of this component nor of one of its direct "
                     f"sub-components")


def _members(conn, prefix=""):
    """(relative name, kind, payload) of a connector's variables and records, recursively."""
    out = []
    for v in conn._variables:
        local = v.name.rsplit(".", 1)[-1]
        out.append((prefix + local, "var", v))
    for name, child in conn._children.items():
        if isinstance(child, Record) and child.overdetermined:
            out.append((prefix + name, "overdetermined", child))
        else:
            out += _members(child, prefix + name + ".")
    return out


def flatten(tree: InstanceTree) -> FlatModel:
    table = tree.table
    root = tree.root
    with active_table(table):
        return _flatten(tree, table, root)


def _flatten(tree, table, root):
    eqs: list[FlatEquation] = []
    potentials = _UnionFind()
    flows = _UnionFind()
    flow_sign = {}
    pot_origin = {}
    graph = ConnectionGraph()
    table.connection_graph = graph
    connected_inside = set()

    def link_vars(va, ra, vb, rb, origin):
        if va.shape != vb.shape:
            raise ModelError(f"{origin}: {va.name} has shape {va.shape}, {vb.name} has {vb.shape}")
        for (na, sa, _), (nb, sb, _) in zip(va.elements, vb.elements):
            if va.role == "flow":
                flows.union((na, ra), (nb, rb))
                flow_sign[(na, ra)] = 1 if ra == "inside" else -1
                flow_sign[(nb, rb)] = 1 if rb == "inside" else -1
                if ra == "inside":
                    connected_inside.add(na)
                if rb == "inside":
                    connected_inside.add(nb)
            else:
                potentials.union(na, nb)
                pot_origin.setdefault(nb, origin)

    for comp in tree.components:
        for kind, *args in comp._graph_decls:
            if kind == "root":
                graph.definite_roots.append(graph.add(args[0]))
            elif kind == "potential_root":
                graph.potential_roots[graph.add(args[0])] = args[1]
            else:
                a, b = graph.add(args[0]), graph.add(args[1])
                graph.edges.append((a, b, "branch", comp.full_name()))
                graph.branch_partner[a] = b
                graph.branch_partner[b] = a
        for a, b in comp._connections:
            origin = f"connect({_name_of(a)}, {_name_of(b)})"
            where = comp.full_name()
            if isinstance(a, Component) and isinstance(b, Component):
                ra = _role(comp, _owner_component(a), _name_of(a))
                rb = _role(comp, _owner_component(b), _name_of(b))
                ma, mb = _members(a), _members(b)
                if [m[0] for m in ma] != [m[0] for m in mb]:
                    raise ModelError(
                        f"{origin} in '{where}': {type(a).__name__} and {type(b).__name__} are "
                        f"not compatible connectors (members {[m[0] for m in ma]} vs "
                        f"{[m[0] for m in mb]})")
                for (name, kind, pa), (_, kindb, pb) in zip(ma, mb):
                    if kind == "overdetermined":
                        graph.edges.append((graph.add(pa), graph.add(pb), "connect",
                                            f"{origin} in {where}" if where else origin))
                    else:
                        if pa.role != pb.role:
                            raise ModelError(f"{origin}: member {name} is {pa.role} in one "
                                             f"connector and {pb.role} in the other")
                        link_vars(pa, ra, pb, rb, origin)
            else:
                sa, sb = _signal_elements(table, a), _signal_elements(table, b)
                if len(sa) != len(sb):
                    raise ModelError(f"{origin} in '{where}': {len(sa)} signal elements vs "
                                     f"{len(sb)}")
                for x, y in zip(sa, sb):
                    for s in (x, y):
                        info = table.get(s.name())
                        _role(comp, info.owner, s.name())
                    potentials.union(x.name(), y.name())
                    pot_origin.setdefault(y.name(), origin)

    graph.solve()
    for a, b, kind, origin in graph.tree_edges:
        if kind != "connect":
            continue
        ra, rb = graph.nodes[a], graph.nodes[b]
        for (_, _, va), (_, _, vb) in zip(_members(ra), _members(rb)):
            link_vars(va, "inside", vb, "inside", f"connect({a}, {b})")
    for cut in graph.cuts:
        ra, rb = graph.nodes[cut.a], graph.nodes[cut.b]
        res = type(ra).equality_constraint(ra, rb)
        res = ca.vertcat(*res) if isinstance(res, (list, tuple)) else SX(res)
        for k in range(res.numel()):
            eqs.append(FlatEquation(res[k], cut.origin, f"equalityConstraint({cut.a}, {cut.b})"
                                    f"[{k + 1}] = 0", "loop-residue"))

    sym = {name: info.sym for name, info in table.info.items()}
    for group in potentials.groups():
        first = group[0]
        for other in group[1:]:
            eqs.append(FlatEquation(sym[first] - sym[other], pot_origin.get(other, ""),
                                    f"{first} = {other}", "connection"))
    for group in flows.groups():
        terms = [flow_sign[k] * sym[k[0]] for k in group]
        names = " + ".join(("" if flow_sign[k] > 0 else "-") + k[0] for k in group)
        eqs.append(FlatEquation(ca.sum1(ca.vertcat(*terms)), "", f"{names} = 0", "connection"))
    for comp in tree.components:
        if comp is root or not isinstance(comp, Connector) or \
                isinstance(_owner_component(comp), Connector):
            continue
        for v in comp._variables:
            if v.role != "flow":
                continue
            for name, s, _ in v.elements:
                if name not in connected_inside:
                    eqs.append(FlatEquation(s, comp.full_name(), f"{name} = 0 (unconnected)",
                                            "flow-zero"))

    init_eqs, whens, asserts = [], [], []
    for comp in tree.components:
        origin = comp.full_name()
        table.origin = origin
        for target, binding in comp._bindings:
            res = SX(target) - SX(binding)
            for k in range(res.numel()):
                eqs.append(FlatEquation(res[k], origin, f"{_short(target[k])} = "
                                        f"{_short(SX(binding)[k] if SX(binding).numel() > 1 else binding)}",
                                        "binding"))
        _collect(comp.equations(), origin, eqs, whens, asserts, type(comp).__name__)
        init_w = []
        _collect(comp.initial_equations(), origin, init_eqs, init_w, asserts,
                 type(comp).__name__)
        if init_w:
            raise ModelError(f"{origin}: when-clauses are not allowed in initial_equations()")

    variables = {}
    inputs = []
    for comp in tree.components:
        for v in comp._variables:
            for k, (name, s, _) in enumerate(v.elements):
                start = v.element_attr("start", k)
                start_expr = None
                if isinstance(start, SX):
                    start_expr, start = start, None
                fixed = v.element_attr("fixed", k)
                if fixed is None:
                    fixed = v.decl.variability == "discrete"
                variables[name] = FlatVariable(
                    name, s, v.decl.variability, v.decl.vtype,
                    None if start is None else float(start), bool(fixed),
                    v.element_attr("nominal", k), v.element_attr("min", k),
                    v.element_attr("max", k), v.attrs.get("unit") or "",
                    v.attrs.get("description") or "", v.attrs.get("state_select") or "default",
                    v.decl.causality, comp.full_name(), start_expr,
                    "start" in v.modified)
                if v.decl.causality == "input" and comp is root:
                    inputs.append(name)
    flat = FlatModel(type(root).__name__, tree, variables, eqs, init_eqs, whens, asserts, [],
                     graph, inputs)
    _extract_conditions(flat, table)
    return flat


def _name_of(x):
    if isinstance(x, Component):
        return x.full_name()
    x = SX(x)
    return x.name() if x.numel() == 1 and x.is_symbolic() else str(x)


def _signal_elements(table, x):
    x = SX(x)
    out = []
    for k in range(x.numel()):
        e = x[k]
        if not e.is_symbolic() or table.get(e.name()) is None or \
                table.get(e.name()).kind != "variable":
            raise ModelError(f"connect() of '{_short(x)}': only connectors and signal variables "
                             f"(RealInput, RealOutput) can be connected")
        out.append(e)
    return out


def _collect(items, origin, eqs, whens, asserts, cls):
    if items is None:
        return
    if isinstance(items, (list, tuple)):
        for it in items:
            _collect(it, origin, eqs, whens, asserts, cls)
        return
    if isinstance(items, When):
        reinits, assigns, term = [], [], None
        for st in items.statements:
            for s in (st if isinstance(st, (list, tuple)) else [st]):
                if isinstance(s, Reinit):
                    reinits.append((s.var, s.value))
                elif isinstance(s, Terminate):
                    term = s.message
                elif isinstance(s, SX):
                    for k in range(s.numel()):
                        e = s[k]
                        if not e.is_op(ca.OP_EQ) or not e.dep(0).is_symbolic():
                            raise ModelError(f"{origin}: a when-clause equation must read "
                                             f"'variable == expression', got {_short(e)}")
                        assigns.append((e.dep(0), e.dep(1)))
                else:
                    raise ModelError(f"{origin}: unsupported statement in a when-clause: {s!r}")
        whens.append(FlatWhen(SX(items.condition), reinits, assigns, term, origin))
        return
    if isinstance(items, Assert):
        asserts.append(FlatAssert(SX(items.condition), items.message, items.level, origin))
        return
    from ..lang.expressions import Equation
    if isinstance(items, Equation):
        r = SX(items.residual)
        for k in range(r.numel()):
            eqs.append(FlatEquation(r[k], origin, items.text or f"{_short(r[k])} = 0"))
        return
    if isinstance(items, (bool, int, float)):
        raise ModelError(f"equations() of {cls} '{origin}' returned the constant {items!r}: an "
                         f"equation between two numbers (write lhs == rhs with at least one "
                         f"variable)")
    if isinstance(items, (SX, ca.DM)):
        items = SX(items)
        for k in range(items.numel()):
            e = items[k]
            if not e.is_op(ca.OP_EQ):
                raise ModelError(f"equations() of {cls} '{origin}' returned {_short(e)}, which "
                                 f"is not an equation; write lhs == rhs")
            eqs.append(FlatEquation(e.dep(0) - e.dep(1), origin,
                                    f"{_short(e.dep(0))} = {_short(e.dep(1))}"))
        return
    raise ModelError(f"equations() of {cls} '{origin}' returned {items!r}; expected equations "
                     f"(lhs == rhs), when(...) or Assert(...)")


def _extract_conditions(flat: FlatModel, table):
    """The event conditions: relations (condition symbols) that the model still uses."""
    exprs = [e.residual for e in flat.equations + flat.initial_equations]
    for w in flat.whens:
        exprs += [w.condition] + [v for _, v in w.reinits] + [v for _, v in w.assignments]
    exprs += [a.condition for a in flat.asserts]
    if not exprs or not table.relations:
        return
    used = {s.name() for s in ca.symvar(ca.vertcat(*exprs))}
    # a relation may be used only inside another relation's operands
    pending = [n for n in used if n in table.relations]
    while pending:
        rel = table.relations[pending.pop()]
        for s in ca.symvar(ca.vertcat(rel.lhs, rel.rhs)):
            if s.name() in table.relations and s.name() not in used:
                used.add(s.name())
                pending.append(s.name())
    for name, rel in table.relations.items():
        if name not in used:
            continue
        text = f"{_short(rel.lhs)} {'<' if rel.strict else '<='} {_short(rel.rhs)}"
        flat.conditions.append(Condition(rel.sym, rel.rhs - rel.lhs, rel.strict, rel.origin,
                                         text))
