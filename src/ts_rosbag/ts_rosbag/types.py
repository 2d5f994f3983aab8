"""Message types by name: rclpy classes for (de)serialization, definitions for bag schemas."""

from __future__ import annotations

import importlib
from functools import cache
from typing import Any

from rosbags.typesys import Stores, get_typestore

from .errors import UnknownMessageTypeError

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)


def normalise_type_name(msgtype: str) -> str:
    """``pkg/Msg`` or ``pkg/msg/Msg`` -> ``pkg/msg/Msg``."""
    parts = msgtype.split('/')
    if len(parts) == 2:
        return f'{parts[0]}/msg/{parts[1]}'
    if len(parts) == 3 and all(parts):
        return msgtype
    raise UnknownMessageTypeError(f'{msgtype!r} is not a ROS message type name (pkg/msg/Type)')


@cache
def message_class(msgtype: str) -> Any:
    """The rclpy message class for ``pkg/msg/Type`` (importable without ``rclpy.init``)."""
    pkg, kind, name = normalise_type_name(msgtype).split('/')
    try:
        module = importlib.import_module(f'{pkg}.{kind}')
        return getattr(module, name)
    except (ImportError, AttributeError) as err:
        raise UnknownMessageTypeError(
            f'message type {msgtype} is not installed (no Python module {pkg}.{kind}.{name})'
        ) from err


@cache
def message_definition(msgtype: str) -> tuple[str, str]:
    """(ros2msg definition text, RIHS01 type hash) for a bag schema of ``msgtype``."""
    name = normalise_type_name(msgtype)
    try:
        text, _ = TYPESTORE.generate_msgdef(name, ros_version=2)
        return text, TYPESTORE.hash_rihs01(name)
    except KeyError as err:
        raise UnknownMessageTypeError(
            f'message type {msgtype} has no known definition, cannot record it'
        ) from err


def serialize(msg: Any) -> bytes:
    """CDR bytes of an rclpy message."""
    from rclpy.serialization import serialize_message

    return serialize_message(msg)


def deserialize(data: bytes | memoryview, msgtype: str) -> Any:
    """An rclpy message from CDR bytes."""
    from rclpy.serialization import deserialize_message

    return deserialize_message(bytes(data), message_class(msgtype))
