/**/sensor_sim:
  ros__parameters:
    # Recording to replay: .npz sequence, .mcap bag (or rosbag2 directory), OpenPose JSON directory
    # or bimacs take (a bare name such as demo_session.npz is also looked up in
    # share/avar_ros/data); '' = generate a synthetic session from seed and duration.
    recording: ''
    # Frame rate of an OpenPose JSON directory or bimacs take (frames/s).
    fps: 30.0
    # Replay speed factor (2.0 = twice as fast); stamps are compressed alike.
    rate: 1.0
    # Start again after the last message instead of exiting.
    loop: false
    # frame_id of the published skeleton frames (camera frame).
    frame_id: camera
    # Seconds to wait before the first message, so that subscribers can match.
    start_delay: 1.0
    # The replay (and its start_delay) begins only once the skeleton and transcript topics each
    # have this many matched subscriptions, so a slow discovery loses no frame; 0 = do not wait.
    wait_for_subscribers: 0
    # Seed of the generated synthetic session (recording empty).
    seed: 0
    # Seconds of the generated synthetic session (recording empty).
    duration: 60.0
    # Publish /clock from a steady replay clock (run the other nodes with use_sim_time:=true); a
    # looped replay then repeats its stamps and /clock jumps back at every loop (ros2 bag play --clock).
    publish_clock: false
    # '' = publish the recording's transcripts; 'espeak' = speak its lines with espeak-ng onto
    # /audio (for speech_node; no transcripts then); a WAV path = replay that file onto /audio.
    audio: ''
    # Sample rate of the spoken lines (audio: espeak), Hz.
    audio_rate: 16000
    # Seconds of audio per AudioChunk.
    audio_chunk: 0.05
    # espeak-ng voice of the spoken lines.
    audio_voice: en-us
    # White noise this many dB below the speech; 0 = faint room noise only.
    audio_snr_db: 0.0
