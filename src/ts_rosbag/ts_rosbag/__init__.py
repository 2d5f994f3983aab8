"""rosbag2 MCAP folders for the task-space selection workspace.

Reading goes through rosbags (MCAP and sqlite3 storage); writing streams MCAP with periodic
flushes so that a killed recorder loses at most the last second. Messages are rclpy message
objects; raw CDR is passed through untouched where asked.
"""

from .errors import BagError, UnknownMessageTypeError
from .qos import NAMED_PROFILES, QosSpec, qos_spec
from .reader import BagReader, TopicInfo, open_bag
from .types import deserialize, message_class, serialize
from .writer import BagWriter, ReindexResult, reindex_bag

__all__ = [
    'NAMED_PROFILES',
    'BagError',
    'BagReader',
    'BagWriter',
    'QosSpec',
    'ReindexResult',
    'TopicInfo',
    'UnknownMessageTypeError',
    'deserialize',
    'message_class',
    'open_bag',
    'qos_spec',
    'reindex_bag',
    'serialize',
]
