# Progress of the bag recorder; the plant uses it in lock-step mode to bound how far it
# runs ahead of the recorder, so that no sample is dropped from a bounded DDS history.

std_msgs/Header header
string[] topics                 # topics with a subscription matched to at least one publisher
uint64 progress_count           # messages received so far on the progress topic
string progress_topic           # the topic counted (the plant's attitude topic)
uint64[] topic_counts           # messages received so far on each of topics, in their order
string[] excluded_topics        # topics of the graph it does not record (exclude_regex, several types)
