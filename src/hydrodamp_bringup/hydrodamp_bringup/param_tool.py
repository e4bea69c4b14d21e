"""``hydrodamp param``: read and set a running node's parameters, for a venv without ros2cli.

    hydrodamp param NODE                  every parameter of the node with its value
    hydrodamp param NODE NAME             one parameter
    hydrodamp param NODE NAME VALUE       set it (VALUE read as YAML: 0.2, true, damping); the node's
                                          answer is printed, a refusal with its reason (exit 1)

NODE is the node's name, e.g. ``/hydrodamp_controller``. What ``ros2 param get/set`` does on a full
ROS install; DDS stays on loopback unless the environment says otherwise.
"""
from __future__ import annotations

import sys

import yaml

from hydrodamp_common import cli
from hydrodamp_common.dds import loopback_default
from hydrodamp_common.errors import ConfigError


def _value(v):
    """rcl_interfaces ParameterValue -> Python."""
    from rcl_interfaces.msg import ParameterType as T
    return {T.PARAMETER_BOOL: lambda: v.bool_value, T.PARAMETER_INTEGER: lambda: v.integer_value,
            T.PARAMETER_DOUBLE: lambda: v.double_value, T.PARAMETER_STRING: lambda: v.string_value,
            T.PARAMETER_DOUBLE_ARRAY: lambda: list(v.double_array_value),
            T.PARAMETER_INTEGER_ARRAY: lambda: list(v.integer_array_value),
            T.PARAMETER_BOOL_ARRAY: lambda: list(v.bool_array_value),
            T.PARAMETER_STRING_ARRAY: lambda: list(v.string_array_value)}.get(v.type, lambda: None)()


def _parameter_value(value, current):
    """A ParameterValue of the type the parameter has now (a 1 for a double parameter is 1.0)."""
    from rcl_interfaces.msg import ParameterType as T
    from rcl_interfaces.msg import ParameterValue
    t = current.type
    if t == T.PARAMETER_DOUBLE and isinstance(value, (int, float)) and not isinstance(value, bool):
        return ParameterValue(type=t, double_value=float(value))
    if t == T.PARAMETER_INTEGER and isinstance(value, int) and not isinstance(value, bool):
        return ParameterValue(type=t, integer_value=value)
    if t == T.PARAMETER_BOOL and isinstance(value, bool):
        return ParameterValue(type=t, bool_value=value)
    if t == T.PARAMETER_STRING:
        return ParameterValue(type=t, string_value=str(value))
    if t == T.PARAMETER_DOUBLE_ARRAY and isinstance(value, list):
        return ParameterValue(type=t, double_array_value=[float(x) for x in value])
    raise ConfigError("VALUE", value, f"does not fit the parameter's type ({t})")


def run(node_name: str, name: str | None, value: str | None, timeout_s: float = 20.0, out=sys.stdout) -> int:
    import rclpy
    from rcl_interfaces.msg import Parameter
    from rcl_interfaces.srv import GetParameters, ListParameters, SetParameters
    node_name = "/" + node_name.strip("/")
    rclpy.init()
    node = rclpy.create_node("hydrodamp_param")
    try:
        def call(srv, suffix, req):
            cl = node.create_client(srv, f"{node_name}/{suffix}")
            if not cl.wait_for_service(timeout_sec=timeout_s):
                raise ConfigError("NODE", node_name, f"no such node answering on this domain after {timeout_s:g} s")
            fut = cl.call_async(req)
            rclpy.spin_until_future_complete(node, fut, timeout_sec=timeout_s)
            if not fut.done():
                raise ConfigError("NODE", node_name, f"did not answer in {timeout_s:g} s")
            return fut.result()
        names = [name] if name else sorted(call(ListParameters, "list_parameters", ListParameters.Request()).result.names)
        got = call(GetParameters, "get_parameters", GetParameters.Request(names=names)).values
        if len(got) != len(names):          # an undeclared name: the node answers with no values
            raise ConfigError("NAME", name, f"not a parameter of {node_name}")
        if value is None:
            for n, v in zip(names, got):
                if v.type == 0:
                    raise ConfigError("NAME", n, f"not a parameter of {node_name}")
                print(f"{n}: {_value(v)}", file=out)
            return 0
        if got[0].type == 0:
            raise ConfigError("NAME", name, f"not a parameter of {node_name}")
        req = SetParameters.Request(parameters=[Parameter(name=name, value=_parameter_value(yaml.safe_load(value), got[0]))])
        res = call(SetParameters, "set_parameters", req).results[0]
        if not res.successful:
            print(f"refused: {res.reason}", file=out)
            return 1
        print(f"{name}: {value} (set)", file=out)
        return 0
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def main(argv: list[str] | None = None) -> int:
    ap = cli.parser("hydrodamp param", __doc__)
    ap.add_argument("node", help="the node's name, e.g. /hydrodamp_controller")
    ap.add_argument("name", nargs="?", default=None, help="a parameter (default: list them all)")
    ap.add_argument("value", nargs="?", default=None, help="set it to this (YAML scalar)")
    ap.add_argument("--timeout-s", type=float, default=20.0, help="how long to wait for the node (a suite just started)")
    a = ap.parse_args(argv)

    def body() -> int:
        loopback_default()
        return run(a.node, a.name, a.value, a.timeout_s)
    return cli.run("hydrodamp param", body, a.debug)


if __name__ == "__main__":
    raise SystemExit(main())
