/markers:
  ros__parameters:
    # Activities YAML whose order gives each activity its colour; empty = the installed
    # config/activities.yaml.
    activities_file: ''
    # Seconds a marker stays without a newer skeleton, so that stale markers vanish.
    lifetime: 0.5
    # Metres: diameter of the joint spheres.
    joint_diameter: 0.05
    # Metres: width of the bone lines.
    bone_width: 0.02
    # Metres: height of the activity text.
    text_height: 0.12
    # Metres from the head (mean of the detected head joints) to the activity text, along up_axis.
    text_offset: 0.3
    # Up in the skeleton's frame: '-y' in a camera optical frame (OpenPose, the synthetic data),
    # '+z' in a base or map frame (REP 103). One of +x, -x, +y, -y, +z, -z.
    up_axis: '-y'
    # Metres per pixel for 2D skeletons, drawn in the z = 0 plane of their frame (x = u, y = v,
    # scaled); 0 = skip 2D skeletons (counted as skipped_2d).
    pixel_scale: 0.001
    # Seconds of stamp time after which an activity is no longer shown above the skeleton.
    activity_timeout: 5.0
