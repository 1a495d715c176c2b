# Load-weigh signal of the wheelset's axle (air-spring pressure → load), as trains measure it
# for brake control. header.stamp: sensor time; header.frame_id: "wheelset".

std_msgs/Header header
float64 load_n                  # measured axle load W [N]
float64 variance                # variance of the measurement [N^2]
