# DDS telemetry tests (filled by the telemetry issue).
