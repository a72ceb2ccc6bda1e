"""Playback of a TUM bag (the real ones are bz2-compressed: rosbag reads them as they are).

Lockstep (the default): the next depth frame is published only after the mapper's ScanStats for
the previous one arrived, so no frame is ever dropped however slow the pipeline. With a rate, the
frames are published at rate x their recorded timing, and the pipeline drops what it cannot
keep up with, as with a live camera.
"""
import struct
import threading
import time

import genpy
import rosbag
import rospy
from sensor_msgs.msg import CameraInfo, Image
from tf2_msgs.msg import TFMessage

from polyhedral_exploration.msg import ScanStats

DEPTH_TOPIC = "/camera/depth/image"
INFO_TOPIC = "/camera/depth/camera_info"
RGB_TOPIC = "/camera/rgb/image_color"


class PlaybackError(RuntimeError):
    pass


# What reading a damaged bag can raise, inside rosbag and the messages' deserialization.
BAG_ERRORS = (rosbag.ROSBagException, genpy.DeserializationError, genpy.SerializationError,
              struct.error, UnicodeDecodeError, ValueError, KeyError, IndexError, TypeError,
              OSError, EOFError, MemoryError)

# The message class each topic must hold (a damaged bag's stored definition may differ from it).
TOPIC_CLASSES = {"/tf": TFMessage, INFO_TOPIC: CameraInfo, DEPTH_TOPIC: Image, RGB_TOPIC: Image}


def check_bag(bag_path):
    """The number of depth frames in the bag, after checking that its index reads and that its
    topics hold the message types of a TUM bag; PlaybackError (one line) otherwise. Needs no ROS
    master."""
    try:
        with rosbag.Bag(bag_path) as bag:
            topics = bag.get_type_and_topic_info().topics
            for topic, expected in TOPIC_CLASSES.items():
                if topic in topics and topics[topic].msg_type != expected._type:
                    raise PlaybackError("%s: %s holds %s messages, not %s" % (
                        bag_path, topic, topics[topic].msg_type, expected._type))
            count = bag.get_message_count(topic_filters=[DEPTH_TOPIC])
    except BAG_ERRORS as error:
        raise PlaybackError("%s: not a readable bag (%s: %s)"
                            % (bag_path, type(error).__name__, error)) from None
    if count == 0:
        raise PlaybackError("%s: no depth frames on %s" % (bag_path, DEPTH_TOPIC))
    return count


class LockstepPlayer(object):
    """Plays a bag; lockstep waits, after each depth frame, for a ScanStats of that frame on every
    topic of `stats_topic` (a name or a list of names: several mappers fed the same frames)."""

    def __init__(self, bag_path, stats_topic="scan_stats", rate=0.0, frame_timeout_s=120.0,
                 max_frames=0):
        self.bag_path = bag_path
        self.rate = rate
        self.frame_timeout_s = frame_timeout_s
        self.max_frames = max_frames
        topics = [stats_topic] if isinstance(stats_topic, str) else list(stats_topic)
        self.stats = []  # ScanStats of the frames played, in order (of the first topic)
        self.stats_by_topic = {topic: [] for topic in topics}
        self._waiting = set()  # topics yet to report the frame being played
        self._waiting_for = None
        self._condition = threading.Condition()
        self._tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=100)
        self._info_pub = rospy.Publisher(INFO_TOPIC, CameraInfo, queue_size=5)
        self._depth_pub = rospy.Publisher(DEPTH_TOPIC, Image, queue_size=5)
        self._rgb_pub = rospy.Publisher(RGB_TOPIC, Image, queue_size=5)
        self._stats_subs = [rospy.Subscriber(topic, ScanStats, self._on_stats, topic,
                                             queue_size=100) for topic in topics]
        self._first_topic = topics[0]

    def _on_stats(self, msg, topic):
        with self._condition:
            if topic in self._waiting and msg.header.stamp == self._waiting_for:
                self.stats_by_topic[topic].append(msg)
                if topic == self._first_topic:
                    self.stats.append(msg)
                self._waiting.discard(topic)
                self._condition.notify_all()

    def wait_for_pipeline(self, timeout_s=60.0):
        """Until the depth and camera-info topics and the stats topic are connected."""
        deadline = time.time() + timeout_s
        while not rospy.is_shutdown():
            if (self._depth_pub.get_num_connections() > 0 and
                    self._info_pub.get_num_connections() > 0 and
                    all(sub.get_num_connections() > 0 for sub in self._stats_subs)):
                time.sleep(0.5)  # let the other side's subscriptions settle
                return
            if time.time() > deadline:
                raise PlaybackError("no mapper pipeline subscribed to %s within %.0f s"
                                    % (DEPTH_TOPIC, timeout_s))
            time.sleep(0.1)

    def frame_count(self):
        """The depth frames the bag holds (at most max_frames); PlaybackError for a bag that
        cannot be read or holds none."""
        count = check_bag(self.bag_path)
        return min(count, self.max_frames) if self.max_frames > 0 else count

    def play(self, progress=None):
        """Plays the bag; returns the ScanStats of the frames (lockstep), or [] (rate). A bag
        that turns out damaged half-way raises PlaybackError."""
        try:
            return self._play(progress)
        except BAG_ERRORS as error:
            raise PlaybackError("%s: damaged bag after %d frames (%s: %s)" % (
                self.bag_path, len(self.stats), type(error).__name__, error)) from None

    def _play(self, progress):
        played = 0
        first_bag_time = first_wall_time = None
        with rosbag.Bag(self.bag_path) as bag:
            for topic, msg, bag_time in bag.read_messages(
                    topics=["/tf", INFO_TOPIC, DEPTH_TOPIC, RGB_TOPIC]):
                if rospy.is_shutdown():
                    break
                expected = TOPIC_CLASSES[topic]
                if msg._type != expected._type or msg._md5sum != expected._md5sum:
                    raise PlaybackError("%s: a message on %s is not a %s (type %s, md5sum %s): "
                                        "a damaged bag" % (self.bag_path, topic, expected._type,
                                                           msg._type, msg._md5sum))
                if self.rate > 0.0:  # free-running: keep the recorded timing, scaled
                    if first_bag_time is None:
                        first_bag_time, first_wall_time = bag_time.to_sec(), time.time()
                    delay = (bag_time.to_sec() - first_bag_time) / self.rate - (
                        time.time() - first_wall_time)
                    if delay > 0:
                        time.sleep(delay)
                if topic == "/tf":
                    self._tf_pub.publish(msg)
                elif topic == INFO_TOPIC:
                    self._info_pub.publish(msg)
                elif topic == RGB_TOPIC:
                    self._rgb_pub.publish(msg)
                else:
                    self._publish_depth(msg)
                    played += 1
                    if progress:
                        progress(played)
                    if self.max_frames > 0 and played >= self.max_frames:
                        break
        return self.stats

    def _publish_depth(self, msg):
        if self.rate > 0.0:
            self._depth_pub.publish(msg)
            return
        with self._condition:
            self._waiting_for = msg.header.stamp
            self._waiting = set(self.stats_by_topic)
            self._depth_pub.publish(msg)
            deadline = time.time() + self.frame_timeout_s
            while self._waiting and not rospy.is_shutdown():
                remaining = deadline - time.time()
                if remaining <= 0:
                    raise PlaybackError("%s did not report frame %.6f within %.0f s"
                                        % (" and ".join(sorted(self._waiting)),
                                           msg.header.stamp.to_sec(), self.frame_timeout_s))
                self._condition.wait(min(remaining, 0.5))
            self._waiting_for = None


def summary(stats):
    """One dict of what the mapper reported for the frames played."""
    def median(values):
        values = sorted(values)
        return values[len(values) // 2] if values else 0.0

    keyframes = [s for s in stats if s.keyframe]
    return {
        "frames": len(stats),
        "integrated": sum(1 for s in stats if s.integrated),
        "failed": sum(1 for s in stats if not s.integrated),
        "keyframes": len(keyframes),
        "median_total_ms_per_keyframe": median([s.total_ms for s in keyframes]),
        "median_frame_ms_per_keyframe": median([s.frame_ms for s in keyframes]),
        "median_scan_ms_per_keyframe": median([s.scan_ms for s in keyframes]),
        "median_union_ms_per_keyframe": median([s.union_ms for s in keyframes]),
        "median_simplify_ms_per_keyframe": median([s.simplify_ms for s in keyframes]),
        "median_plan_ms": median([s.plan_ms for s in stats]),
        "map_faces": stats[-1].map_faces if stats else 0,
        "map_blocks": stats[-1].map_blocks if stats else 0,
        "failures": [(s.header.stamp.to_sec(), s.union_status) for s in stats if not s.integrated],
    }


def stats_to_dict(s):
    return {"stamp": s.header.stamp.to_sec(), "frame": s.frame, "integrated": s.integrated,
            "keyframe": s.keyframe, "union_status": s.union_status, "retries": s.retries,
            "welded_clusters": s.welded_clusters, "welds_refused": s.welds_refused,
            "intersection_vertices": s.intersection_vertices, "unsimplified_faces": s.unsimplified_faces,
            "news_fraction": s.news_fraction, "scan_ms": s.scan_ms,
            "union_ms": s.union_ms, "simplify_ms": s.simplify_ms, "validate_ms": s.validate_ms, "other_ms": s.other_ms,
            "frame_ms": s.frame_ms, "plan_ms": s.plan_ms, "total_ms": s.total_ms, "scan_faces": s.scan_faces,
            "map_blocks": s.map_blocks, "map_faces": s.map_faces,
            "map_vertices": s.map_vertices, "map_bytes": s.map_bytes}
