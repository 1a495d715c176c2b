# Progress and end-of-stream of one pipeline node, for flow control and clean shutdown.
# Producers (simulator, replay, estimator, detector) say how many messages they have published
# per topic; consumers (estimator, detector, recorder) say up to which stamp they have
# processed. A node that will publish nothing more sets finished; a consumer that has received
# the announced counts of every finished producer knows that it has seen the whole stream.
# header.stamp: the newest message stamp published (producer) or processed (consumer);
# header.frame_id: the node name.

std_msgs/Header header
string node                     # name of the reporting node
bool finished                   # true once the node publishes nothing more on its topics
string[] topics                 # topics the node published (producer) or consumed (consumer)
uint64[] counts                 # messages published (producer) or received (consumer), per topic
string[] published_topics       # the topics among `topics` that this node publishes
uint32[] subscriptions          # matched subscriptions of each published topic (a producer starts
                                #   only once every downstream link of the graph is matched)
uint32[] publishers             # matched publishers of each of `topics` that the node consumes
                                #   (0 for its published ones): a consumer's reader must have
                                #   matched every producer too, or it would miss their first
                                #   messages (volatile topics)
