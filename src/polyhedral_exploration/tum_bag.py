"""TUM RGB-D folder -> a bag with the layout of the real TUM bags.

Topics: /camera/depth/image (32FC1, metres), /camera/depth/camera_info, /camera/rgb/image_color
(rgb8, when the folder has RGB images) and /tf with /world -> /kinect -> /openni_camera ->
/openni_rgb_frame -> /openni_rgb_optical_frame at every depth stamp. world -> kinect is the ground
truth, which TUM gives for the colour camera's optical centre in the optical convention (z
forward, x right, y down), so the rest of the chain is the identity and world <- optical frame is
exactly the pose build_map uses for the same frame.
"""
import numpy as np
import rosbag
import rospy
from geometry_msgs.msg import TransformStamped
from PIL import Image as PilImage
from sensor_msgs.msg import CameraInfo, Image
from tf2_msgs.msg import TFMessage

from polyhedral_exploration.atomic_output import atomic_path
from polyhedral_exploration.tum_folder import MAX_POSE_OFFSET_S, read_tum_folder

DEPTH_COUNTS_PER_METRE = 5000.0
OPTICAL_FRAME = "/openni_rgb_optical_frame"
TF_CHAIN = ["/world", "/kinect", "/openni_camera", "/openni_rgb_frame", OPTICAL_FRAME]
# The ROS default intrinsics of the TUM bags (freiburg1 included): 640 x 480, fx = fy = 525.
DEFAULT_INTRINSICS = (525.0, 525.0, 319.5, 239.5)


MAX_IMAGE_SIDE = 2048  # pixels, as the C++ readers' kMaxDepthImageSide


def _open_image(path):
    """A PIL image of `path`, its size checked before its pixels are decoded."""
    try:
        image = PilImage.open(path)
    except (OSError, SyntaxError, ValueError, PilImage.DecompressionBombError) as error:
        raise ValueError("%s: not a readable image (%s)" % (path, error)) from None
    width, height = image.size
    if not (2 <= width <= MAX_IMAGE_SIDE and 2 <= height <= MAX_IMAGE_SIDE):
        raise ValueError("%s: %dx%d pixels; allowed: 2 to %d a side"
                         % (path, width, height, MAX_IMAGE_SIDE))
    return image


def read_depth_png(path):
    """Depth in metres (float32, NaN where missing) of a 16-bit TUM depth PNG."""
    image = _open_image(path)
    if image.mode not in ("I;16", "I", "I;16B"):
        raise ValueError("%s: not a 16-bit grey PNG (mode %s)" % (path, image.mode))
    try:
        counts = np.asarray(image, dtype=np.float32)
    except (OSError, SyntaxError, ValueError) as error:
        raise ValueError("%s: cannot decode (%s)" % (path, error)) from None
    depth = counts / DEPTH_COUNTS_PER_METRE
    depth[counts == 0] = np.nan
    return depth


def depth_image_msg(depth, stamp, frame_id):
    msg = Image()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.height, msg.width = depth.shape
    msg.encoding = "32FC1"
    msg.is_bigendian = 0
    msg.step = 4 * msg.width
    msg.data = depth.astype("<f4").tobytes()
    return msg


def rgb_image_msg(path, stamp, frame_id):
    try:
        rgb = np.asarray(_open_image(path).convert("RGB"), dtype=np.uint8)
    except (OSError, SyntaxError) as error:
        raise ValueError("%s: cannot decode (%s)" % (path, error)) from None
    msg = Image()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.height, msg.width = rgb.shape[:2]
    msg.encoding = "rgb8"
    msg.step = 3 * msg.width
    msg.data = rgb.tobytes()
    return msg


def camera_info_msg(width, height, stamp, frame_id, intrinsics=DEFAULT_INTRINSICS):
    fx, fy, cx, cy = intrinsics
    msg = CameraInfo()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.width, msg.height = width, height
    msg.distortion_model = "plumb_bob"
    msg.D = [0.0] * 5
    msg.K = [fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0]
    msg.R = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    msg.P = [fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    return msg


def tf_msg(pose, stamp):
    """The /world -> ... -> optical chain: the ground truth, then identities."""
    msg = TFMessage()
    for k in range(len(TF_CHAIN) - 1):
        t = TransformStamped()
        t.header.stamp = stamp
        t.header.frame_id = TF_CHAIN[k]
        t.child_frame_id = TF_CHAIN[k + 1]
        if k == 0:
            (t.transform.translation.x, t.transform.translation.y, t.transform.translation.z,
             t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z,
             t.transform.rotation.w) = pose
        else:
            t.transform.rotation.w = 1.0
        msg.transforms.append(t)
    return msg


def write_tum_bag(folder, bag_path, compression="none", max_frames=0, progress=None):
    """Writes the bag, all or nothing (a failure leaves no partial bag, and an old one as it was);
    returns (frames written, depth frames without a pose)."""
    frames, without_pose = read_tum_folder(folder)
    if max_frames > 0:
        frames = frames[:max_frames]
    if not frames:
        raise ValueError("%s: no depth frame has a ground-truth pose within %g s (%d without one); "
                         "nothing written" % (folder, MAX_POSE_OFFSET_S, without_pose))
    with atomic_path(bag_path) as temporary:
        with rosbag.Bag(temporary, "w", compression=compression) as bag:
            for i, frame in enumerate(frames):
                stamp = rospy.Time.from_sec(frame.stamp)
                depth = read_depth_png(frame.depth_path)
                bag.write("/tf", tf_msg(frame.pose, stamp), stamp)
                bag.write("/camera/depth/camera_info",
                          camera_info_msg(depth.shape[1], depth.shape[0], stamp, OPTICAL_FRAME),
                          stamp)
                bag.write("/camera/depth/image", depth_image_msg(depth, stamp, OPTICAL_FRAME),
                          stamp)
                if frame.rgb_path:
                    bag.write("/camera/rgb/image_color",
                              rgb_image_msg(frame.rgb_path, stamp, OPTICAL_FRAME), stamp)
                if progress:
                    progress(i + 1, len(frames))
    return len(frames), without_pose
