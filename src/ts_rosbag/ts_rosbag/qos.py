"""QoS profiles as stored in rosbag2 metadata (version 9 layout) and as rclpy uses them."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import yaml

_INFINITE = {'sec': 2147483647, 'nsec': 4294967295}


@dataclass(frozen=True)
class QosSpec:
    """The parts of a QoS profile that matter for replay: reliability, durability, history."""

    reliability: str = 'reliable'  # 'reliable' | 'best_effort'
    durability: str = 'volatile'  # 'volatile' | 'transient_local'
    history: str = 'keep_last'  # 'keep_last' | 'keep_all'
    depth: int = 10

    def to_metadata(self) -> dict[str, Any]:
        """One entry of ``offered_qos_profiles`` in rosbag2 metadata version 9."""
        return {
            'history': self.history,
            'depth': self.depth,
            'reliability': self.reliability,
            'durability': self.durability,
            'deadline': dict(_INFINITE),
            'lifespan': dict(_INFINITE),
            'liveliness': 'automatic',
            'liveliness_lease_duration': dict(_INFINITE),
            'avoid_ros_namespace_conventions': False,
        }

    def to_rclpy(self) -> Any:
        """An ``rclpy.qos.QoSProfile`` with these settings."""
        from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

        return QoSProfile(
            depth=max(1, self.depth),
            history=(HistoryPolicy.KEEP_ALL if self.history == 'keep_all'
                     else HistoryPolicy.KEEP_LAST),
            reliability=(ReliabilityPolicy.BEST_EFFORT if self.reliability == 'best_effort'
                         else ReliabilityPolicy.RELIABLE),
            durability=(DurabilityPolicy.TRANSIENT_LOCAL if self.durability == 'transient_local'
                        else DurabilityPolicy.VOLATILE),
        )


NAMED_PROFILES = {
    'reliable': QosSpec(),
    'latched': QosSpec(durability='transient_local', depth=1),
    'sensor': QosSpec(reliability='best_effort', depth=5),
}


def qos_spec(qos: QosSpec | str | None) -> QosSpec:
    """A QosSpec from a spec, a named profile (reliable, latched, sensor) or None (reliable)."""
    if qos is None:
        return NAMED_PROFILES['reliable']
    if isinstance(qos, QosSpec):
        return qos
    try:
        return NAMED_PROFILES[qos]
    except KeyError:
        known = sorted(NAMED_PROFILES)
        raise ValueError(f'unknown QoS profile {qos!r}; use one of {known}') from None


def _enum_name(value: Any) -> str:
    name = getattr(value, 'name', value)
    return str(name).lower()


def from_rosbags(profiles: list[Any]) -> QosSpec | None:
    """The first profile of a rosbags ``Qos`` list (what a bag's metadata offers), if any."""
    if not profiles:
        return None
    first = profiles[0]
    reliability = _enum_name(first.reliability)
    durability = _enum_name(first.durability)
    return QosSpec(
        reliability='best_effort' if reliability == 'best_effort' else 'reliable',
        durability='transient_local' if durability == 'transient_local' else 'volatile',
        depth=int(first.depth) if int(first.depth) > 0 else 10,
    )


def from_rclpy(profile: Any) -> QosSpec:
    """A QosSpec from an rclpy QoSProfile (e.g. a discovered publisher's)."""
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

    return QosSpec(
        reliability=('best_effort' if profile.reliability == ReliabilityPolicy.BEST_EFFORT
                     else 'reliable'),
        durability=('transient_local' if profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                    else 'volatile'),
        depth=int(profile.depth) if int(profile.depth) > 0 else 10,
    )


def dump_profiles(profiles: list[QosSpec]) -> str:
    """``offered_qos_profiles`` as the YAML string rosbag2 stores in MCAP channel metadata."""
    return yaml.safe_dump([p.to_metadata() for p in profiles], default_flow_style=False).strip()
