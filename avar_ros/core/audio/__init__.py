"""The speech side: content-verb extraction, word vectors, and the verb-similarity classifier."""
