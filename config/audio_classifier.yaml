/**/audio_classifier:
  ros__parameters:
    # fastText .bin model; empty = $AVAR_FASTTEXT_MODEL (setup builds it; cc.en.300.bin works too).
    model_path: ''
    # Activities YAML (labels, verbs, synonyms); empty = the installed config/activities.yaml.
    activities_file: ''
    # Fusion model file whose fitted audio temperature the softmax uses (the fusion node's model_path);
    # empty = the installed share/avar_ros/models/fusion_default.npz.
    fusion_model_path: ''
    # Answer "unknown" when the verb's best cosine similarity with a class is below this (fitted).
    min_similarity: 0.5
    # Transcripts longer than this many characters are cut (at a word boundary) before parsing.
    max_chars: 2000
    # Resolve light verbs ("I am going to / want to / let me X") down to the content verb X.
    light_verb_resolution: true
    # Score verbs no class lists, and tool / object nouns ("with the rolling pin"), by WordNet
    # (tables cached in $AVAR_CACHE/wordnet, built on first use; setup builds them).
    wordnet_cues: true
    # Also classify std_msgs/String on /speech/text; its outputs carry the receive time as stamp.
    text_topic_enabled: false
