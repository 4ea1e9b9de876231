# A block of microphone samples (published by a capture driver or sensor_sim, read by speech_node).
std_msgs/Header header      # stamp = capture time of the first sample, frame_id = microphone
uint32 sample_rate          # Hz (8000-48000 accepted)
uint8 channels              # interleaved
int16[] samples
