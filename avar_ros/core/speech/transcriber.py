"""Streaming transcription: chunks in, one transcript per utterance out, decoded on a worker.

The endpointer runs in the caller's thread (cheap); decoding runs on one worker thread. At a
pause the utterance so far is decoded speculatively; when the endpoint confirms that pause, that
result is published as soon as it is ready, so the wait for the endpoint and the decoding
overlap. When speech resumes instead, the speculative job is discarded and the whole utterance is
decoded at its end. A speculative decode leaves the recogniser's second look (rescoring) pending
until the pause is confirmed, so discarded speculations cost no rescoring.
"""
import queue
import threading
import time
from collections import Counter
from dataclasses import dataclass
from typing import Callable, Dict, Optional, Tuple

from avar_ros.core.speech.audio import chunk_problem, NS, resample, to_mono
from avar_ros.core.speech.endpoint import EndpointConfig, Endpointer, Segment

STAMP_TOLERANCE = 0.02  # s a chunk may start before the end of the previous one (clock jitter)


@dataclass(frozen=True)
class Transcription:
    """One recognised utterance: capture times (integer ns), text, confidence, decode seconds."""

    start_ns: int
    end_ns: int
    text: str
    confidence: float
    decode_s: float
    speculative_hit: bool  # decoded at a pause, before the endpoint was confirmed


class StreamingTranscriber:
    """Feeds chunks to an Endpointer and its segments to a recogniser on a worker thread.

    `on_transcript(Transcription)` is called from the worker thread (or from `push` when the
    speculative result was ready first) for every utterance with non-empty text.
    """

    def __init__(self, recogniser, on_transcript: Callable[[Transcription], None],
                 config: EndpointConfig = EndpointConfig(), max_chunk_seconds: float = 10.0,
                 threaded: bool = True):
        """Create the endpointer and start the worker (with `threaded`; else decode inline)."""
        self.recogniser = recogniser
        self.endpointer = Endpointer(config)
        self.counters: Counter = Counter()
        self.max_chunk_seconds = max_chunk_seconds
        self._on_transcript = on_transcript
        self._lock = threading.Lock()
        self._jobs: Dict[Tuple[int, int], dict] = {}  # (serial, speech_end) -> job state
        self._queue: Optional[queue.Queue] = queue.Queue() if threaded else None
        self._worker = threading.Thread(target=self._work, daemon=True) if threaded else None
        if self._worker:
            self._worker.start()

    def push(self, samples, channels: int, rate: int, stamp_ns: int) -> Optional[str]:
        """Take one interleaved int16 chunk captured from `stamp_ns`; return why it was refused.

        Reasons: those of `chunk_problem`, and 'stamp_back' (the chunk starts before the end of
        the previous one).
        """
        problem = chunk_problem(rate, channels, len(samples), self.max_chunk_seconds)
        expected = self.endpointer.expected_ns() if rate == self.endpointer.rate else None
        if problem is None and expected is not None and \
                stamp_ns < expected - STAMP_TOLERANCE * NS:
            problem = 'stamp_back'
        if problem:
            self.counters[f'rejected_{problem}'] += 1
            return problem
        self.counters['chunks'] += 1
        for segment in self.endpointer.push(to_mono(samples, channels), stamp_ns, rate):
            self._segment(segment)
        return None

    def flush(self) -> None:
        """End the current utterance (end of the stream)."""
        for segment in self.endpointer.flush():
            self._segment(segment)

    def cancel(self) -> None:
        """Drop the utterance in progress and every decode not yet published."""
        self.endpointer.cancel()
        with self._lock:
            self._jobs.clear()

    def wait_idle(self, timeout: float = 60.0) -> bool:
        """Wait until every queued decode is done (end of a file; tests)."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            with self._lock:
                if not any(j['final'] for j in self._jobs.values()):
                    return True
            time.sleep(0.01)
        return False

    def close(self) -> None:
        """Stop the worker thread."""
        if self._queue is not None:
            self._queue.put(None)
            self._worker.join(timeout=30.0)

    def _segment(self, segment: Segment) -> None:
        key = (segment.serial, segment.speech_end)
        self.counters['speculative' if not segment.final else 'utterances'] += 1
        with self._lock:
            # a job of this utterance with another speech end holds other speech, and a
            # speculative job of an earlier utterance was never confirmed: drop them
            for other in [k for k, j in self._jobs.items() if k != key and (
                    k[0] == segment.serial or not j['final'])]:
                del self._jobs[other]
            job = self._jobs.get(key)
            if job is None:
                job = self._jobs[key] = {'state': 'queued', 'segment': segment,
                                         'final': segment.final, 'hit': False}
                submit = True
            else:
                job['final'] = job['final'] or segment.final
                job['hit'] = segment.final and not job['segment'].final
                job['segment'] = segment if segment.final else job['segment']
                submit = False
            ready = job['state'] == 'decoded' and job['final']
            if ready and job['result'].pending is not None:
                job['state'] = 'looking'  # the second look runs on the worker
                submit, ready = True, False
        if submit:
            self._submit(key)
        elif ready:
            self._publish(key)

    def _submit(self, key) -> None:
        if self._queue is None:
            self._run(key)
        else:
            self._queue.put(key)

    def _work(self) -> None:
        while True:
            key = self._queue.get()
            if key is None:
                return
            self._run(key)

    def _run(self, key) -> None:
        with self._lock:
            job = self._jobs.get(key)
            state = job['state'] if job else None
        if state == 'queued':
            self._decode(key)
        elif state == 'looking':
            self._look(key)

    def _decode(self, key) -> None:
        with self._lock:
            job = self._jobs.get(key)
            if job is None or job['state'] != 'queued':
                return
            job['state'] = 'decoding'
            audio = job['segment'].audio
            rate = job['segment'].rate
            final = job['final']
        t0 = time.perf_counter()
        result = self.recogniser.transcribe(resample(audio, rate), second_look=final)
        with self._lock:
            job = self._jobs.get(key)
            if job is None:
                return
            job.update(state='decoded', result=result, decode_s=time.perf_counter() - t0)
            final = job['final']
            if final and result.pending is not None:
                job['state'] = 'looking'  # confirmed while it was decoded speculatively
        if final and result.pending is not None:
            self._look(key)
        elif final:
            self._publish(key)

    def _look(self, key) -> None:
        """Give a confirmed speculative result its deferred second look, then publish it."""
        with self._lock:
            job = self._jobs.get(key)
            if job is None or job['state'] != 'looking':
                return
            result = job['result']
        t0 = time.perf_counter()
        result = self.recogniser.second_look(result)
        with self._lock:
            job = self._jobs.get(key)
            if job is None:
                return
            job.update(state='decoded', result=result,
                       decode_s=job['decode_s'] + time.perf_counter() - t0)
        self._publish(key)

    def _publish(self, key) -> None:
        with self._lock:
            job = self._jobs.get(key)
            if job is None or job['state'] != 'decoded':
                return
            job['state'] = 'publishing'
        segment, result = job['segment'], job['result']
        self.counters['speculative_hits'] += job['hit']
        if not result.text or not any(ch.isalpha() for ch in result.text):
            self.counters['no_speech'] += 1
        else:
            self.counters['transcripts'] += 1
            self._on_transcript(Transcription(segment.start_ns, segment.end_ns, result.text,
                                              result.confidence, job['decode_s'], job['hit']))
        with self._lock:
            self._jobs.pop(key, None)
