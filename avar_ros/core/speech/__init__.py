"""Speech to text: audio chunks -> utterances (endpointing) -> Whisper transcripts."""
