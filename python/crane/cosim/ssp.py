"""The closed loop as an SSP 1.0 package, `CraneClosedLoop.ssp`, for tools
that take a system rather than FMUs: the two FMUs as resources, the
connection list of `crane.cosim.master`, a parameter set with the demo's values
(`crane.scenario`) and the default experiment
(60 s, 1 ms). The reference `controller.xr` is left open, as the system's
input: an importer drives it (libcosim with a manipulator, Ecos with
set_real, the closed-loop FMU through its input).

    python -m crane.cosim.ssp [OUT_DIR]     # writes OUT_DIR/CraneClosedLoop.ssp

Enumerations (given by name or index) go in as their Integer aliases
(`model_code`, `mode_code`, ...), which every importer can set; libcosim
ignores Enumeration variables.
"""
from __future__ import annotations

import sys
import zipfile
from pathlib import Path
from xml.sax.saxutils import quoteattr

from fmpy import read_model_description

from crane import paths, scenario
from crane.cosim import master

NAME = "CraneClosedLoop"
# The name of the components' parameter sets: one set in importers that group
# them by name (Ecos: `init(parameter_set="demo")`); libcosim applies them as they are.
PARAMETER_SET = "demo"
SSD_NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}
_TYPE = {"Real": "Real", "Integer": "Integer", "Enumeration": "Integer", "Boolean": "Boolean"}


def parameter_values(start: dict, variables: dict) -> dict:
    """name -> (SSP type, value) of the start values, Enumerations by alias."""
    out = {}
    for name, value in start.items():
        v = variables[name]
        if v.type == "Enumeration":
            alias = variables.get(name + "_code")
            if alias is None:
                raise ValueError(f"{name} is an Enumeration without an Integer alias")
            value = master.enumeration_index(v, value)
            name, v = alias.name, alias
        out[name] = (_TYPE[v.type], value)
    return out


def _value(kind, value):
    if kind == "Boolean":
        return "true" if value else "false"
    if kind == "Integer":
        return str(int(value))
    return repr(float(value))


def ssd(starts: dict | None = None) -> str:
    """The SystemStructureDescription text; starts: element -> {variable: value}."""
    starts = starts if starts is not None else {"plant": scenario.PLANT, "controller": scenario.CONTROLLER}
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        "<ssd:SystemStructureDescription "
        + " ".join(f'xmlns:{k}="{v}"' for k, v in SSD_NS.items())
        + f' version="1.0" name="{NAME}">',
        f'  <ssd:System name="{NAME}" description="The crane\'s closed loop: CranePlant and CraneController">',
        "    <ssd:Elements>",
    ]
    for element, path in paths.elements().items():
        md = read_model_description(str(path))
        variables = {v.name: v for v in md.modelVariables}
        lines.append(
            f'      <ssd:Component name="{element}" type="application/x-fmu-sharedlibrary" '
            f'source="resources/{path.name}">'
        )
        lines.append("        <ssd:Connectors>")
        for v in md.modelVariables:
            if v.causality in ("input", "output") and v.type in _TYPE:
                lines.append(
                    f'          <ssd:Connector name="{v.name}" kind="{v.causality}">'
                    f"<ssc:{_TYPE[v.type]}/></ssd:Connector>"
                )
        lines.append("        </ssd:Connectors>")
        values = parameter_values(starts.get(element, {}), variables)
        if values:
            lines += [
                "        <ssd:ParameterBindings>",
                "          <ssd:ParameterBinding>",
                "            <ssd:ParameterValues>",
                f'              <ssv:ParameterSet version="1.0" name="{PARAMETER_SET}">',
                "                <ssv:Parameters>",
            ]
            for name, (kind, value) in values.items():
                lines.append(
                    f"                  <ssv:Parameter name={quoteattr(name)}>"
                    f'<ssv:{kind} value="{_value(kind, value)}"/></ssv:Parameter>'
                )
            lines += [
                "                </ssv:Parameters>",
                "              </ssv:ParameterSet>",
                "            </ssd:ParameterValues>",
                "          </ssd:ParameterBinding>",
                "        </ssd:ParameterBindings>",
            ]
        lines.append("      </ssd:Component>")
    lines.append("    </ssd:Elements>")
    lines.append("    <ssd:Connections>")
    for src, dst in master.CONNECTIONS:
        (se, sc), (de, dc) = src.split(".", 1), dst.split(".", 1)
        lines.append(
            f'      <ssd:Connection startElement="{se}" startConnector="{sc}" '
            f'endElement="{de}" endConnector="{dc}"/>'
        )
    lines += [
        "    </ssd:Connections>",
        "  </ssd:System>",
        f'  <ssd:DefaultExperiment startTime="0.0" stopTime="{scenario.STOP}"/>',
        "</ssd:SystemStructureDescription>",
        "",
    ]
    return "\n".join(lines)


def write(out_dir: Path | None = None, starts: dict | None = None) -> Path:
    """Writes out_dir/CraneClosedLoop.ssp (default: the FMUs' folder;
    reproducible: fixed entry times)."""
    out_dir = Path(out_dir) if out_dir is not None else paths.FMU_DIR
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / f"{NAME}.ssp"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        entries = [("SystemStructure.ssd", ssd(starts).encode())]
        entries += [(f"resources/{p.name}", p.read_bytes()) for p in paths.elements().values()]
        for name, data in entries:
            z.writestr(zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0)), data, zipfile.ZIP_DEFLATED)
    return path


if __name__ == "__main__":
    print(f"wrote {write(Path(sys.argv[1]) if len(sys.argv) > 1 else None)}")
