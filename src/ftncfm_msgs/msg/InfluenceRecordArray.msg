# All influence records of a data set; published latched once scoring or refinement finishes.
Header header
string dataset_id
string model_id
InfluenceRecord[] records
