"""modelDescription.xml (FMI 2.0 and 3.0) and buildDescription.xml (FMI 3.0)."""
from __future__ import annotations

import datetime
import xml.etree.ElementTree as ET

from .model_data import ModelData, Var

LOG_CATEGORIES = [
    ("logEvents", "events: time and state events, when-clauses, terminate"),
    ("logStatusWarning", "warnings"),
    ("logStatusDiscard", "discarded steps"),
    ("logStatusError", "errors"),
    ("logStatusFatal", "fatal errors"),
]


def _num(v: float) -> str:
    r = repr(float(v))
    return r


def _bool(b) -> str:
    return "true" if b else "false"


def _start_text(var: Var) -> str:
    if var.type == "String":
        return str(var.start)
    if var.type == "Boolean":
        return _bool(var.start and var.start > 0.5)
    if var.type == "Integer":
        return str(int(round(var.start)))
    return _num(var.start)


def model_description(md: ModelData, identifier: str, token: str, source_files: list[str],
                      generation_tool: str) -> bytes:
    return (_fmi2 if md.fmi_version == 2 else _fmi3)(md, identifier, token, source_files,
                                                      generation_tool)


def _common_root(md, version, token_attr, token, generation_tool):
    attrs = {"fmiVersion": version, "modelName": md.name, token_attr: token}
    doc = (type(md.compiled.tree.root).__doc__ or "").strip().splitlines()
    if doc:
        attrs["description"] = doc[0].strip()
    attrs["generationTool"] = generation_tool
    attrs["generationDateAndTime"] = datetime.datetime.now(datetime.timezone.utc).strftime(
        "%Y-%m-%dT%H:%M:%SZ")
    attrs["variableNamingConvention"] = md.naming
    return attrs


def _experiment(md, parent):
    exp = md.experiment
    attrs = {"startTime": _num(exp.start_time), "stopTime": _num(exp.stop_time),
             "tolerance": _num(md.tolerance)}
    if exp.interval:
        attrs["stepSize"] = _num(exp.interval)
    ET.SubElement(parent, "DefaultExperiment", attrs)


def _units(md, parent, version):
    if not md.units:
        return
    ud = ET.SubElement(parent, "UnitDefinitions")
    for unit in sorted(md.units):
        u = ET.SubElement(ud, "Unit", {"name": unit})
        for du, (factor, offset) in sorted(md.units[unit].items()):
            a = {"name": du, "factor": _num(factor)}
            if offset:
                a["offset"] = _num(offset)
            ET.SubElement(u, "DisplayUnit", a)


def _log_categories(parent):
    lc = ET.SubElement(parent, "LogCategories")
    for name, desc in LOG_CATEGORIES:
        ET.SubElement(lc, "Category", {"name": name, "description": desc})


def _var_attrs(var: Var, fmi3: bool):
    a = {"name": var.name, "valueReference": str(var.vr)}
    if var.description:
        a["description"] = var.description
    a["causality"] = var.causality
    a["variability"] = var.variability
    if var.initial is not None and var.causality not in ("input", "independent"):
        a["initial"] = var.initial
    return a


def _type_attrs(var: Var, index_of, fmi3: bool):
    a = {}
    if var.type == "Real":
        if var.unit:
            a["unit"] = var.unit
        if var.display_unit:
            a["displayUnit"] = var.display_unit
        if var.min is not None:
            a["min"] = _num(var.min)
        if var.max is not None:
            a["max"] = _num(var.max)
        if var.nominal is not None and var.nominal > 0:
            a["nominal"] = _num(var.nominal)
    elif var.type == "Integer":
        if var.min is not None:
            a["min"] = str(int(var.min))
        if var.max is not None:
            a["max"] = str(int(var.max))
    if var.start is not None and var.initial != "calculated":
        a["start"] = _start_text(var)
    if var.derivative_of is not None:
        a["derivative"] = str(index_of(var.derivative_of))
    return a


def _fmi2(md: ModelData, identifier, token, source_files, generation_tool) -> bytes:
    root = ET.Element("fmiModelDescription",
                      _common_root(md, "2.0", "guid", token, generation_tool))
    root.set("numberOfEventIndicators", str(len(md.ev_cross)))
    caps = {"modelIdentifier": identifier, "needsExecutionTool": "false",
            "canBeInstantiatedOnlyOncePerProcess": "false",
            "canNotUseMemoryManagementFunctions": "false",
            "canGetAndSetFMUstate": "true", "canSerializeFMUstate": "true",
            "providesDirectionalDerivative": "true"}
    if md.fmu_type == "me":
        el = ET.SubElement(root, "ModelExchange", {**caps, "completedIntegratorStepNotNeeded":
                                                   "false"})
    else:
        el = ET.SubElement(root, "CoSimulation", {**caps,
                                                  "canHandleVariableCommunicationStepSize":
                                                  "true", "canInterpolateInputs": "false",
                                                  "maxOutputDerivativeOrder": "0",
                                                  "canRunAsynchronuously": "false"})
    sf = ET.SubElement(el, "SourceFiles")
    for f in source_files:
        if f.endswith(".c"):
            ET.SubElement(sf, "File", {"name": f})
    _units(md, root, 2)
    _log_categories(root)
    _experiment(md, root)
    mv = ET.SubElement(root, "ModelVariables")
    position = {v.vr: i + 1 for i, v in enumerate(md.vars)}

    def index_of(v):
        return position[v.vr]

    for var in md.vars:
        sv = ET.SubElement(mv, "ScalarVariable", _var_attrs(var, False))
        ET.SubElement(sv, var.type, _type_attrs(var, index_of, False))
    ms = ET.SubElement(root, "ModelStructure")

    def unknowns(parent_name, items, dep_attr):
        if not items:
            return
        parent = ET.SubElement(ms, parent_name)
        for v in items:
            deps = getattr(v, dep_attr)
            ET.SubElement(parent, "Unknown", {"index": str(index_of(v)), "dependencies":
                                              " ".join(str(index_of(d)) for d in
                                                       sorted(deps, key=index_of))})

    unknowns("Outputs", md.outputs, "deps")
    unknowns("Derivatives", md.der_vars, "deps")
    unknowns("InitialUnknowns", md.initial_unknowns, "init_deps")
    return _serialize(root)


def _fmi3(md: ModelData, identifier, token, source_files, generation_tool) -> bytes:
    root = ET.Element("fmiModelDescription",
                      _common_root(md, "3.0", "instantiationToken", token, generation_tool))
    caps = {"modelIdentifier": identifier, "needsExecutionTool": "false",
            "canBeInstantiatedOnlyOncePerProcess": "false",
            "canGetAndSetFMUState": "true", "canSerializeFMUState": "true",
            "providesDirectionalDerivatives": "true", "providesAdjointDerivatives": "false",
            "providesPerElementDependencies": "false"}
    if md.fmu_type == "me":
        ET.SubElement(root, "ModelExchange", {**caps, "needsCompletedIntegratorStep": "true",
                                              "providesEvaluateDiscreteStates": "false"})
    else:
        ET.SubElement(root, "CoSimulation", {**caps,
                                             "canHandleVariableCommunicationStepSize": "true",
                                             "maxOutputDerivativeOrder": "0",
                                             "providesIntermediateUpdate": "false",
                                             "mightReturnEarlyFromDoStep": "true",
                                             "canReturnEarlyAfterIntermediateUpdate": "false",
                                             "hasEventMode": "false",
                                             "providesEvaluateDiscreteStates": "false"})
    _units(md, root, 3)
    _log_categories(root)
    _experiment(md, root)
    mv = ET.SubElement(root, "ModelVariables")
    tag = {"Real": "Float64", "Boolean": "Boolean", "Integer": "Int32"}

    def vr_of(v):
        return v.vr

    for var in md.vars:
        a = _var_attrs(var, True)
        a.update(_type_attrs(var, vr_of, True))
        if var.type == "String":        # FMI 3: the start value is a child element
            start = a.pop("start", None)
            el = ET.SubElement(mv, "String", a)
            if start is not None:
                ET.SubElement(el, "Start", {"value": start})
            continue
        ET.SubElement(mv, tag[var.type], a)
    ms = ET.SubElement(root, "ModelStructure")

    def unknowns(tagname, items, dep_attr):
        for v in items:
            deps = getattr(v, dep_attr)
            ET.SubElement(ms, tagname, {"valueReference": str(v.vr), "dependencies":
                                        " ".join(str(d.vr) for d in sorted(deps, key=vr_of))})

    unknowns("Output", md.outputs, "deps")
    unknowns("ContinuousStateDerivative", md.der_vars, "deps")
    unknowns("InitialUnknown", md.initial_unknowns, "init_deps")
    unknowns("EventIndicator", md.ev_vars, "deps")
    return _serialize(root)


def build_description(identifier: str, source_files: list[str]) -> bytes:
    root = ET.Element("fmiBuildDescription", {"fmiVersion": "3.0"})
    bc = ET.SubElement(root, "BuildConfiguration", {"modelIdentifier": identifier})
    sfs = ET.SubElement(bc, "SourceFileSet", {"language": "C99"})
    for f in source_files:
        if f.endswith(".c"):
            ET.SubElement(sfs, "SourceFile", {"name": f})
    ET.SubElement(bc, "Library", {"name": "m", "description": "the C math library (libm)"})
    return _serialize(root)


def _serialize(root) -> bytes:
    ET.indent(root, space="  ")
    return b'<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="utf-8")
