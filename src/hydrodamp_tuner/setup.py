from setuptools import find_packages, setup

package_name = 'hydrodamp_tuner'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='hydrodamp developers',
    maintainer_email='hydrodamp@example.com',
    description="Extremum-seeking, non-model-based tuner of the damping controller's gain schedule.",
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'tuner = hydrodamp_tuner.cli:main',
        ],
    },
)
