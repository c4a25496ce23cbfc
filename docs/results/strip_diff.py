"""Drop the ``git/main.diff`` attachment from metrics.mcap files brought back from a GPU call.

On the lent machine the copy's git reports the revision this checkout had when the session began, not the
temporary commit of ``slim.sh``, so the diff a run attaches is that stale revision against the slim tree
(16-22 MB) and says nothing about the code that ran. Everything else (schemas, channels, messages, metadata,
other attachments) is copied as it is. Since the twentieth session go.sh trains with ``git_diff=false``, which
stores no diff at all; this is for the runs before it.

    python docs/results/strip_diff.py RUN_DIR/metrics.mcap ...
"""

import os
import sys

from mcap.reader import make_reader
from mcap.writer import Writer

DROPPED = "git/main.diff"


def strip(path: str) -> None:
    tmp = path + ".strip"
    with open(path, "rb") as src, open(tmp, "wb") as dst:
        reader = make_reader(src)
        header = reader.get_header()
        writer = Writer(dst)
        writer.start(header.profile, header.library)
        schema_ids, channel_ids = {}, {}
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            if schema is not None and schema.id not in schema_ids:
                schema_ids[schema.id] = writer.register_schema(schema.name, schema.encoding, schema.data)
            if channel.id not in channel_ids:
                channel_ids[channel.id] = writer.register_channel(
                    channel.topic, channel.message_encoding, schema_ids.get(channel.schema_id, 0), channel.metadata
                )
            writer.add_message(
                channel_ids[channel.id], message.log_time, message.data, message.publish_time, message.sequence
            )
        for metadata in reader.iter_metadata():
            writer.add_metadata(metadata.name, metadata.metadata)
        for attachment in reader.iter_attachments():
            if attachment.name != DROPPED:
                writer.add_attachment(
                    attachment.create_time, attachment.log_time, attachment.name, attachment.media_type, attachment.data
                )
        writer.finish()
    os.replace(tmp, path)


if __name__ == "__main__":
    for name in sys.argv[1:]:
        strip(name)
        print(f"{name}: {os.path.getsize(name)} bytes")
