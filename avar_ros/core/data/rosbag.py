"""rosbag2 recordings (MCAP, the Jazzy default) of avar_msgs topics: read and write.

Uses the `mcap` and `mcap-ros2-support` libraries (ros2 profile, `ros2msg` schemas, CDR messages),
so `ros2 bag play FILE.mcap` replays what this module writes and this module reads what
`ros2 bag record` wrote. Schemas are the .msg definitions with their dependencies concatenated
the way rosbag2 does (`====...` separator lines, `MSG: pkg/Name` headers).
"""
import re
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from mcap_ros2.writer import Writer

from avar_ros.core.data.sequence import NO_LABEL, SkeletonSequence, Utterance
from avar_ros.core.skeleton.body25 import NUM_JOINTS
from avar_ros.ros import topics

SKELETON_ARRAY = 'avar_msgs/msg/SkeletonArray'
TRANSCRIPT = 'avar_msgs/msg/Transcript'
GROUND_TRUTH = 'avar_msgs/msg/GroundTruth'
_PRIMITIVES = {'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16',
               'int32', 'uint32', 'int64', 'uint64', 'string', 'wstring'}
_SEPARATOR = '=' * 80
_REPO_MSGS = Path(__file__).resolve().parents[3] / 'msg_defs' / 'msg'


@dataclass(frozen=True)
class BagTopics:
    """Topic names of a recording: the pipeline's defaults in the root namespace."""

    skeletons: str = '/' + topics.OPENPOSE_SKELETONS
    transcript: str = '/' + topics.SPEECH_TRANSCRIPT
    ground_truth: str = '/' + topics.GROUND_TRUTH


def _msg_file(package: str, name: str) -> Path:
    """Find `<package>/msg/<name>.msg` in the ament index, or avar_msgs in this repository."""
    candidates = []
    try:
        from ament_index_python.packages import (PackageNotFoundError,
                                                 get_package_share_directory)
        try:
            candidates.append(Path(get_package_share_directory(package)) / 'msg' / f'{name}.msg')
        except PackageNotFoundError:
            pass
    except ImportError:
        pass
    if package == 'avar_msgs':
        candidates.append(_REPO_MSGS / f'{name}.msg')
    for path in candidates:
        if path.is_file():
            return path
    raise ValueError(f'message definition {package}/msg/{name}.msg not found '
                     '(source the ROS environment)')


def message_definition(datatype: str) -> str:
    """Return the full ros2msg definition of `datatype` ('pkg/msg/Name') with its dependencies."""
    package, _, name = datatype.split('/')
    texts: Dict[str, str] = {}

    def visit(pkg: str, msg: str) -> None:
        key = f'{pkg}/{msg}'
        if key in texts:
            return
        text = _msg_file(pkg, msg).read_text()
        texts[key] = text
        for line in text.splitlines():
            line = line.split('#')[0].strip()
            if not line:
                continue
            field_type = re.split(r'[\[<]', line.split()[0])[0]
            if '=' in line.split()[0] or field_type in _PRIMITIVES:
                continue
            dep_pkg, _, dep = field_type.rpartition('/')
            visit(dep_pkg.replace('/msg', '') or pkg, dep)

    visit(package, name)
    root = texts.pop(f'{package}/{name}')
    parts = [root.rstrip('\n')]
    parts += [f'{_SEPARATOR}\nMSG: {key}\n{text.rstrip()}' for key, text in texts.items()]
    return '\n'.join(parts) + '\n'


def _time(seconds: float) -> dict:
    nanos = int(round(seconds * 1e9))
    return {'sec': nanos // 1_000_000_000, 'nanosec': nanos % 1_000_000_000}


def _ns(seconds: float) -> int:
    return max(int(round(seconds * 1e9)), 0)


def write_bag(path, sequence: SkeletonSequence, frame_id: str = 'camera',
              topics: BagTopics = BagTopics()) -> Path:
    """Write a sequence as a rosbag2 MCAP file; return its path.

    Skeleton frames go to `topics.skeletons` (SkeletonArray, model BODY_25), utterances to
    `topics.transcript` (Transcript at its end, `start` = its start), per-frame labels to
    `topics.ground_truth` (GroundTruth, stamp of the frame). Message log times are the stamps.
    Utterance labels (which activity a line names) have no field in Transcript and are not kept.
    """
    path = Path(path)
    events = []  # (log time ns, order, topic, schema key, message)
    for i, (stamp, frame, ids) in enumerate(zip(sequence.stamps, sequence.frames,
                                                sequence.person_ids)):
        header = {'stamp': _time(stamp), 'frame_id': frame_id}
        skeletons = [{'person_id': int(pid), 'keypoints': [
            {'x': float(x), 'y': float(y), 'z': float(z), 'confidence': float(c)}
            for x, y, z, c in joints]} for joints, pid in zip(frame, ids)]
        events.append((_ns(stamp), 0, topics.skeletons, SKELETON_ARRAY,
                       {'header': header, 'model': 'BODY_25', 'is_3d': bool(sequence.is_3d),
                        'skeletons': skeletons}))
        if sequence.labels is not None:
            events.append((_ns(stamp), 1, topics.ground_truth, GROUND_TRUTH,
                           {'header': header, 'label': str(sequence.labels[i])}))
    for u in sequence.utterances:
        events.append((_ns(u.end), 2, topics.transcript, TRANSCRIPT, {
            'header': {'stamp': _time(u.end), 'frame_id': ''}, 'start': _time(u.start),
            'text': u.text, 'confidence': float(u.confidence)}))
    events.sort(key=lambda e: (e[0], e[1]))
    with open(path, 'wb') as stream:
        writer = Writer(stream)
        schemas = {}
        for log_time, _, topic, datatype, message in events:
            if datatype not in schemas:
                schemas[datatype] = writer.register_msgdef(datatype,
                                                           message_definition(datatype))
            writer.write_message(topic, schemas[datatype], message, log_time=log_time,
                                 publish_time=log_time)
        writer.finish()
    return path


def _sec(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def read_bag(path, topics: Optional[BagTopics] = None) -> SkeletonSequence:
    """Read a rosbag2 MCAP file into a SkeletonSequence.

    Args:
        path: an .mcap file, or a rosbag2 directory holding one.
        topics: read only these topics; default every channel of each avar_msgs type.

    Returns:
        Frames from SkeletonArray, utterances from Transcript (label None), per-frame labels from
        GroundTruth messages with the stamp of a frame (None when the bag has none).

    Raises:
        ValueError: unreadable file, or no SkeletonArray message (the message names the file).
    """
    path = Path(path)
    if path.is_dir():
        files = sorted(path.glob('*.mcap'))
        if not files:
            raise ValueError(f'{path}: no .mcap file in the bag directory')
        path = files[0]
    wanted = {SKELETON_ARRAY: topics.skeletons, TRANSCRIPT: topics.transcript,
              GROUND_TRUTH: topics.ground_truth} if topics else {}
    stamps: List[float] = []
    frames: List[np.ndarray] = []
    ids: List[np.ndarray] = []
    utterances: List[Utterance] = []
    truth: Dict[int, str] = {}
    is_3d = None
    try:
        with open(path, 'rb') as stream:
            messages = list(make_reader(stream, decoder_factories=[DecoderFactory()])
                            .iter_decoded_messages(log_time_order=True))
        for schema, channel, _, msg in messages:
            datatype, topic = schema.name, channel.topic
            if wanted and wanted.get(datatype) != topic:
                continue
            if datatype == SKELETON_ARRAY:
                stamps.append(_sec(msg.header.stamp))
                frames.append(np.array([[(k.x, k.y, k.z, k.confidence) for k in s.keypoints]
                                        for s in msg.skeletons], np.float32).reshape(
                                            -1, NUM_JOINTS, 4))
                ids.append(np.array([s.person_id for s in msg.skeletons], np.int32))
                is_3d = bool(msg.is_3d) if is_3d is None else is_3d
            elif datatype == TRANSCRIPT:
                utterances.append(Utterance(start=_sec(msg.start), end=_sec(msg.header.stamp),
                                            text=msg.text, confidence=float(msg.confidence)))
            elif datatype == GROUND_TRUTH:
                truth[_ns(_sec(msg.header.stamp))] = msg.label
    except (McapError, OSError, struct.error, EOFError, KeyError, ValueError) as err:
        raise ValueError(f'{path}: not a readable MCAP recording ({err})') from None
    if not frames:
        raise ValueError(f'{path}: no {SKELETON_ARRAY} messages')
    order = np.argsort(stamps, kind='stable')
    labels = (np.array([truth.get(_ns(stamps[i]), NO_LABEL) for i in order]) if truth
              else None)
    return SkeletonSequence(stamps=np.asarray(stamps)[order], frames=[frames[i] for i in order],
                            person_ids=[ids[i] for i in order], is_3d=bool(is_3d),
                            labels=labels, utterances=sorted(utterances, key=lambda u: u.end),
                            source=f'rosbag2 {path}')
